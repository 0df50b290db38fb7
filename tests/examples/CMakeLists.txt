# The examples, tested: the Python client (Debian's python3-grpcio, stubs
# generated at build time) and the Node.js client (@grpc/grpc-js from
# tools/node_modules) against the real headeye-server, frame for frame, and
# with the CLI over one matrix of cases (client_matrix.json); the
# reference plan evaluator (examples/engine) against the model library over
# a sweep, through the proto3 JSON an engine receives.
find_package(nlohmann_json REQUIRED)

headeye_test(headeye_python_client_test LABEL examples SOURCES python_client_test.cc
  DEFINES "HEADEYE_PYTHON_CLIENT=\"${PROJECT_SOURCE_DIR}/examples/python/headeye_client.py\""
          "HEADEYE_PYTHON_STUBS=\"${HEADEYE_PYTHON_STUB_DIR}\"")
add_dependencies(headeye_python_client_test headeye_python_stubs)

# The evaluator is dependency-free C++17; the library is only for its test.
add_library(headeye_engine_example ${PROJECT_SOURCE_DIR}/examples/engine/plan_evaluator.cc)
# Included as "plan_evaluator.h", as an engine that copied the two files does.
target_include_directories(headeye_engine_example PUBLIC ${PROJECT_SOURCE_DIR}/examples/engine)
headeye_test(plan_evaluator_test LABEL examples SOURCES plan_evaluator_test.cc
  LIBS headeye_engine_example headeye::wire nlohmann_json::nlohmann_json)

# Node.js and the npm packages (tools/node_modules) come from
# scripts/setup.sh; where either is missing the test fails saying so. The
# path found here is a hint: the test also looks on PATH at run time.
find_program(HEADEYE_NODE_EXECUTABLE node)
headeye_test(node_client_test LABEL examples SOURCES node_client_test.cc
  LIBS headeye::wire nlohmann_json::nlohmann_json
  DEFINES "HEADEYE_NODE_PATH=\"${HEADEYE_NODE_EXECUTABLE}\""
          "HEADEYE_NODE_CLIENT=\"${PROJECT_SOURCE_DIR}/examples/node/headeye_client.mjs\""
          "HEADEYE_NODE_MODULES=\"${PROJECT_SOURCE_DIR}/tools/node_modules\""
          "HEADEYE_SHORTEST_MODULE=\"${PROJECT_SOURCE_DIR}/examples/node/shortest.mjs\""
          "HEADEYE_SHORTEST_HARNESS=\"${CMAKE_CURRENT_SOURCE_DIR}/js/print_shortest.mjs\"")

# One matrix of cases (client_matrix.json) for the CLI, the Python client and
# the Node.js client alike, their CSV outputs compared to each other.
headeye_test(client_matrix_test LABEL examples SOURCES client_matrix_test.cc
  LIBS nlohmann_json::nlohmann_json TIMEOUT 600
  DEFINES "HEADEYE_CLIENT_MATRIX=\"${CMAKE_CURRENT_SOURCE_DIR}/client_matrix.json\""
          "HEADEYE_PYTHON_CLIENT=\"${PROJECT_SOURCE_DIR}/examples/python/headeye_client.py\""
          "HEADEYE_PYTHON_STUBS=\"${HEADEYE_PYTHON_STUB_DIR}\""
          "HEADEYE_NODE_PATH=\"${HEADEYE_NODE_EXECUTABLE}\""
          "HEADEYE_NODE_CLIENT=\"${PROJECT_SOURCE_DIR}/examples/node/headeye_client.mjs\""
          "HEADEYE_NODE_MODULES=\"${PROJECT_SOURCE_DIR}/tools/node_modules\"")
add_dependencies(client_matrix_test headeye_python_stubs)

# examples/game_loop: 1,000 NPCs on one live session, checked by the example
# against SynthesizeScript, on the real server and in process.
add_executable(headeye_game_loop ${PROJECT_SOURCE_DIR}/examples/game_loop/game_loop.cc)
target_link_libraries(headeye_game_loop PRIVATE headeye::client)
headeye_test(game_loop_test LABEL examples SOURCES game_loop_test.cc
  DEFINES "HEADEYE_GAME_LOOP=\"$<TARGET_FILE:headeye_game_loop>\"")
add_dependencies(game_loop_test headeye_game_loop)

# examples/python/live_client.py on the real server = `headeye live`.
headeye_test(python_live_test LABEL examples SOURCES python_live_test.cc
  LIBS nlohmann_json::nlohmann_json
  DEFINES "HEADEYE_PYTHON_LIVE=\"${PROJECT_SOURCE_DIR}/examples/python/live_client.py\""
          "HEADEYE_PYTHON_STUBS=\"${HEADEYE_PYTHON_STUB_DIR}\"")
add_dependencies(python_live_test headeye_python_stubs)

# Export formats and plots (issue 5): the writers and the plot in-process,
# the CLI, and the real consumers of the files run as child processes: the
# Khronos glTF validator and three.js in Node (tools/node_modules, installed
# by scripts/setup.sh), and Blender where it is installed (skipped if not);
# and the same files and plots made through a real headeye-server.
set(headeye_export_defs
  HEADEYE_BIN="$<TARGET_FILE:headeye>"
  HEADEYE_SERVER_BIN="$<TARGET_FILE:headeye-server>"
  HEADEYE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
  HEADEYE_EXPORT_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
)

find_package(nlohmann_json REQUIRED)

foreach(suite writers plot consumers)
  add_executable(export_${suite}_test ${suite}_test.cc)
  target_link_libraries(export_${suite}_test PRIVATE
    headeye_cli headeye_test_support nlohmann_json::nlohmann_json
    PkgConfig::CAIRO GTest::gtest_main)
  target_compile_definitions(export_${suite}_test PRIVATE ${headeye_export_defs})
  add_dependencies(export_${suite}_test headeye headeye-server)
  gtest_discover_tests(export_${suite}_test PROPERTIES LABELS export TIMEOUT 120)
endforeach()

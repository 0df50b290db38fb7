# The test suites, one directory per source directory (model, proto, server,
# client, export, plot, examples, deploy, package, bench) plus support, the
# shared test library: tolerance helpers, temporary directories, the
# subprocess runner and the one headeye-server launcher.
find_package(gRPC CONFIG REQUIRED)
include(GoogleTest)

# Debian's python3 (it has python3-grpcio, python3-yaml), not whatever
# python3 comes first in PATH.
find_program(HEADEYE_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

add_library(headeye_test_support INTERFACE)
target_include_directories(headeye_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_test_support INTERFACE headeye::model headeye::proto
  gRPC::grpc++ GTest::gtest GTest::gmock)
target_compile_definitions(headeye_test_support INTERFACE
  "HEADEYE_SERVER_PATH=\"$<TARGET_FILE:headeye-server>\""
  "HEADEYE_CLI_PATH=\"$<TARGET_FILE:headeye>\""
  "HEADEYE_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\""
  "HEADEYE_TOOLS_DIR=\"${PROJECT_SOURCE_DIR}/tools\""
  "HEADEYE_DEBIAN_PYTHON3=\"${HEADEYE_DEBIAN_PYTHON3}\"")

# headeye_test(<name> LABEL <label> SOURCES <files...> [LIBS <libs...>]
#              [TIMEOUT <s>]): a GoogleTest executable linked with the
# support library, run after the programs it may start are built, its tests
# discovered as "<label>.<Suite>.<Test>".
function(headeye_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS;DEFINES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE headeye_test_support ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${T_DEFINES})
  add_dependencies(${name} headeye-server headeye)
  gtest_discover_tests(${name}
    TEST_PREFIX "${T_LABEL}."
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

add_subdirectory(support)
add_subdirectory(model)
add_subdirectory(behaviour)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(export)
add_subdirectory(plot)
add_subdirectory(examples)
add_subdirectory(deploy)
add_subdirectory(package)
add_subdirectory(calibration)
add_subdirectory(view)
if(HEADEYE_BUILD_C_API)
  add_subdirectory(capi)
endif()
if(HEADEYE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The C API's suites: the C++ one against headeye::Clip (invalid input,
# values bit for bit, threads), and the C# binding compiled with mcs and run
# with mono against the CLI's frames.
#
# The C++ suite links the model and GoogleTest only, not headeye_test_support:
# that links headeye's protobuf messages, which libheadeye_c holds a copy
# of, and protobuf aborts a process that registers one .proto file twice.
add_executable(headeye_capi_test capi_test.cc)
target_include_directories(headeye_capi_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(headeye_capi_test PRIVATE
  "HEADEYE_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_link_libraries(headeye_capi_test PRIVATE headeye::c headeye::model
  absl::strings GTest::gtest GTest::gmock GTest::gtest_main)
gtest_discover_tests(headeye_capi_test
  TEST_PREFIX "capi."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS capi)

# The C# binding under Mono (scripts/setup.sh installs mono-mcs and
# mono-runtime with the test packages).
find_program(HEADEYE_MCS mcs REQUIRED)
find_program(HEADEYE_MONO mono REQUIRED)
add_test(NAME capi.csharp_binding
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/csharp_test.sh
    ${HEADEYE_MCS} ${HEADEYE_MONO} $<TARGET_FILE:headeye>
    $<TARGET_FILE_DIR:headeye_c> ${PROJECT_SOURCE_DIR})
set_tests_properties(capi.csharp_binding PROPERTIES LABELS capi TIMEOUT 300)

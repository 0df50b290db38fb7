# End-to-end suites for the `headeye` binary, run as a separate process, and
# the self-test of the shared subprocess helper they use.
set(HEADEYE_CLI_PATH_DEFINE "HEADEYE_CLI_PATH=\"$<TARGET_FILE:headeye>\"")

add_executable(headeye_cli_test cli_test.cc)
target_link_libraries(headeye_cli_test PRIVATE headeye_test_support GTest::gtest_main)
target_compile_definitions(headeye_cli_test PRIVATE ${HEADEYE_CLI_PATH_DEFINE})
add_dependencies(headeye_cli_test headeye)
gtest_discover_tests(headeye_cli_test
  TEST_PREFIX "cli."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS cli)

add_executable(headeye_subprocess_test subprocess_test.cc)
target_link_libraries(headeye_subprocess_test PRIVATE headeye_test_support GTest::gtest_main)
gtest_discover_tests(headeye_subprocess_test
  TEST_PREFIX "support."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS support)

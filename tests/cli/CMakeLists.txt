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

# Requirements of issue 2 that client/main.cc does not meet yet (see
# known_bugs_test.cc). Each runs on its own and is expected to fail; when one
# passes, ctest reports it, and the test moves to cli_test.cc.
add_executable(headeye_cli_known_bugs_test known_bugs_test.cc)
target_link_libraries(headeye_cli_known_bugs_test PRIVATE headeye_test_support GTest::gtest_main)
target_compile_definitions(headeye_cli_known_bugs_test PRIVATE ${HEADEYE_CLI_PATH_DEFINE})
add_dependencies(headeye_cli_known_bugs_test headeye)
foreach(known_bug NonNumericValueNamesFlagAndRange HelpDocumentsEveryFlagWithUnitAndRange)
  add_test(NAME cli.known_bug.${known_bug}
           COMMAND headeye_cli_known_bugs_test --gtest_filter=CliKnownBug.${known_bug})
  set_tests_properties(cli.known_bug.${known_bug} PROPERTIES WILL_FAIL TRUE LABELS cli)
endforeach()

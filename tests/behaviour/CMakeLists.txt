# The behaviour library's suites: its invalid-input matrix first, then the
# statistics of behaviour-spec section 7 over long seeded runs (measured on
# the chosen targets and on the synthesized frames), determinism by seed,
# and causality (a choice never reads later turns).
add_executable(headeye_behaviour_test
  behaviour_validation_test.cc
  behaviour_statistics_test.cc
  live_behaviour_test.cc
)
target_include_directories(headeye_behaviour_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_behaviour_test PRIVATE headeye::behaviour headeye::model
  GTest::gtest GTest::gmock GTest::gtest_main)
gtest_discover_tests(headeye_behaviour_test
  TEST_PREFIX "behaviour."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS behaviour TIMEOUT 300)

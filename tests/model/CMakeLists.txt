# The model library's suites: the invalid-input matrix, values worked out by
# hand (figure 9, the rows, clamping, X = 0 and +-90, both modes), every
# property of docs/model-spec.md section 6 over a sweep, and the plan
# mechanics; then gaze scripts (docs/behaviour-spec.md sections 2 and 3):
# their invalid-input matrix, values against a second implementation,
# NATURAL's smoothness, blinks, and scale.
add_executable(headeye_model_test
  validation_test.cc
  paper_values_test.cc
  gaze_locked_values_test.cc
  properties_test.cc
  plan_test.cc
  numbers_test.cc
  golden_digest_test.cc
  natural_test.cc
  profiles_test.cc
  script_validation_test.cc
  script_values_test.cc
  script_blinks_test.cc
  script_natural_test.cc
  script_scale_test.cc
  script_causality_test.cc
  live_clip_test.cc
  live_session_test.cc
  extreme_tables_test.cc
  clip_test.cc
  points_validation_test.cc
  points_test.cc
  pursuit_test.cc
)
target_include_directories(headeye_model_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_model_test PRIVATE headeye::model GTest::gtest GTest::gmock GTest::gtest_main)
gtest_discover_tests(headeye_model_test
  TEST_PREFIX "model."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS model)

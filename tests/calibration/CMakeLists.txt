# Model files (always built: the runtime loads them) and, with
# HEADEYE_BUILD_CALIBRATION, the calibration library: the bad-input matrix
# of the recordings format, each analysis step on hand-made signals, the
# simulator, the report, and the simulate -> calibrate round trip.
add_executable(headeye_model_file_test model_file_test.cc)
# Like the model's suites, these start no programs: plain executables on
# the support library (which defines HEADEYE_SOURCE_DIR).
target_link_libraries(headeye_model_file_test PRIVATE headeye_model_file
  headeye_test_support GTest::gtest_main)
gtest_discover_tests(headeye_model_file_test
  TEST_PREFIX "model_file."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS calibration)

if(HEADEYE_BUILD_CALIBRATION)
  add_executable(headeye_calibration_test
    analysis_test.cc
    bootstrap_test.cc
    calibrate_test.cc
    random_test.cc
    recordings_test.cc
    report_test.cc
    round_trip_test.cc
    simulate_test.cc
    trajectory_test.cc
  )
  target_link_libraries(headeye_calibration_test PRIVATE headeye::calibration
    headeye_test_support PkgConfig::CAIRO GTest::gtest_main)
  target_include_directories(headeye_calibration_test PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(headeye_calibration_test
    TEST_PREFIX "calibration."
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS calibration)
endif()

# headeye view in a real browser (Debian's chromium, headless, driven by
# puppeteer-core from tools/node_modules; both installed by scripts/setup.sh's
# full profile) and headeye play --vmc to a loopback UDP receiver.
#
# The view suite is registered by hand rather than with headeye_test: its
# 10-minute load test is a wall-clock bound, so it runs alone (RUN_SERIAL),
# not beside another suite's processes under ctest -j.
add_executable(headeye_view_test view_test.cc)
target_link_libraries(headeye_view_test PRIVATE headeye_test_support headeye_cli
  GTest::gtest_main)
target_compile_definitions(headeye_view_test PRIVATE
  "HEADEYE_VIEW_TEST_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}\"")
add_dependencies(headeye_view_test headeye-server headeye)
set(view_load_test ViewBrowserTest.TenMinuteClipLoadsWithinTwoSeconds)
gtest_discover_tests(headeye_view_test
  TEST_PREFIX "view."
  TEST_FILTER "-${view_load_test}"
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS view TIMEOUT 300)
add_test(NAME view.${view_load_test}
  COMMAND headeye_view_test --gtest_filter=${view_load_test})
set_tests_properties(view.${view_load_test} PROPERTIES
  LABELS view TIMEOUT 300 RUN_SERIAL TRUE)

headeye_test(headeye_vmc_test LABEL view SOURCES vmc_test.cc
  LIBS headeye_cli TIMEOUT 120)

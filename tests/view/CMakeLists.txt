# headeye view in a real browser (Debian's chromium, headless, driven by
# puppeteer-core from tools/node_modules; both installed by scripts/setup.sh's
# full profile) and headeye play --vmc to a loopback UDP receiver.
headeye_test(headeye_view_test LABEL view SOURCES view_test.cc
  LIBS headeye_cli TIMEOUT 300
  DEFINES "HEADEYE_VIEW_TEST_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}\"")
headeye_test(headeye_vmc_test LABEL view SOURCES vmc_test.cc
  LIBS headeye_cli TIMEOUT 120)

# Deployment (issue 4): horizontal scaling on one machine (three real
# servers behind the CLI's round_robin channel) and the Kubernetes manifests
# checked against the real server. deploy/test-image.sh, run by
# scripts/test.sh after ctest, covers the container image.
find_package(gRPC CONFIG REQUIRED)

add_executable(headeye_scale_out_test scale_out_test.cc)
target_link_libraries(headeye_scale_out_test PRIVATE headeye_test_support
  headeye_remote gRPC::grpc++ absl::strings GTest::gtest_main)
target_compile_definitions(headeye_scale_out_test PRIVATE
  "HEADEYE_SERVER_PATH=\"$<TARGET_FILE:headeye-server>\""
  "HEADEYE_CLI_PATH=\"$<TARGET_FILE:headeye>\"")
add_dependencies(headeye_scale_out_test headeye-server headeye)
gtest_discover_tests(headeye_scale_out_test
  TEST_PREFIX "deploy."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS deploy TIMEOUT 300)

# Debian's python3 (it has python3-yaml), not whatever python3 comes first
# in PATH.
find_program(HEADEYE_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME deploy.manifests
  COMMAND ${HEADEYE_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/manifest_test.py)
set_tests_properties(deploy.manifests PROPERTIES
  LABELS deploy TIMEOUT 120
  ENVIRONMENT "HEADEYE_SERVER=$<TARGET_FILE:headeye-server>;HEADEYE_CLI=$<TARGET_FILE:headeye>")

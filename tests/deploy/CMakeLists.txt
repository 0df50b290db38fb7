# Deployment: horizontal scaling on one machine (three real servers behind
# the client's round_robin channel) and the Kubernetes manifests checked
# against the real server. deploy/test-image.sh, run by scripts/test.sh after
# ctest, covers the container image; its apt-source lookup is tested here.
headeye_test(headeye_scale_out_test LABEL deploy SOURCES scale_out_test.cc
  LIBS headeye::client absl::strings)

add_test(NAME deploy.manifests
  COMMAND ${HEADEYE_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/manifest_test.py)
set_tests_properties(deploy.manifests PROPERTIES
  LABELS deploy TIMEOUT 120
  ENVIRONMENT "HEADEYE_SERVER=$<TARGET_FILE:headeye-server>;HEADEYE_CLI=$<TARGET_FILE:headeye>")

add_test(NAME deploy.apt_sources
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apt_sources_test.sh)
set_tests_properties(deploy.apt_sources PROPERTIES LABELS deploy TIMEOUT 60)

# The pod's nginx front (deploy/nginx/nginx.conf) in front of the real
# server: an HTTP/2 rapid-reset flood gets GOAWAY and leaves the server's
# memory and a good client's calls alone.
add_test(NAME deploy.front
  COMMAND ${HEADEYE_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/front_test.py)
set_tests_properties(deploy.front PROPERTIES
  LABELS deploy TIMEOUT 180
  ENVIRONMENT "HEADEYE_SERVER=$<TARGET_FILE:headeye-server>")

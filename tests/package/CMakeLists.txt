# The installed package as a game backend uses it: `cmake --install` this
# build into a temporary prefix, configure and build a small consumer
# project against it with find_package(headeye), and run it (the model
# in-process, the client against a live headeye-server, an export writer,
# the raw headeye.v1 stubs).
add_test(NAME package.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh
    ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
    $<TARGET_FILE:headeye-server> ${CMAKE_COMMAND} "${HEADEYE_SANITIZE}")
set_tests_properties(package.find_package_consumer PROPERTIES
  LABELS package TIMEOUT 600)

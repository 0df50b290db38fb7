# The installed package as a game backend uses it: `cmake --install` this
# build into a temporary prefix, configure and build small consumer
# projects against it with find_package(headeye), and run them: the model
# component alone with the RPC stack unfindable (model_consumer), and every
# library (consumer: the model in-process, the client against a live
# headeye-server, an export writer, a model file, the raw headeye.v1 stubs).
add_test(NAME package.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh
    ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
    $<TARGET_FILE:headeye-server> ${CMAKE_COMMAND} "${HEADEYE_SANITIZE}")
set_tests_properties(package.find_package_consumer PROPERTIES
  LABELS package TIMEOUT 600)

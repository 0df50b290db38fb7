# Export formats: the writers in-process and through the CLI, and the real
# consumers of the files run as child processes: the Khronos glTF validator
# and three.js in Node (tools/node_modules, installed by scripts/setup.sh),
# Blender where it is installed (skipped if not), and the same files made
# through a real headeye-server.
find_package(nlohmann_json REQUIRED)
foreach(suite writers consumers rigs)
  headeye_test(export_${suite}_test LABEL export SOURCES ${suite}_test.cc
    LIBS headeye_cli headeye::export headeye::plot nlohmann_json::nlohmann_json PkgConfig::CAIRO
    TIMEOUT 120
    DEFINES "HEADEYE_EXPORT_TEST_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}\"")
endforeach()

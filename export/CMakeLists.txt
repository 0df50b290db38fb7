# headeye::export: a clip's frames as csv, jsonl, glTF/GLB and BVH. TinyGLTF
# (Debian's libtinygltf-dev, on nlohmann-json) is compiled header-only into
# gltf_writer.cc, so nothing extra is needed at run time.
find_package(nlohmann_json REQUIRED)
add_library(headeye_export
  bvh_writer.cc
  frame_writer.cc
  gltf_writer.cc
  named_rig.cc
)
add_library(headeye::export ALIAS headeye_export)
set_target_properties(headeye_export PROPERTIES EXPORT_NAME export)
target_include_directories(headeye_export
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_export
  PUBLIC headeye::model absl::status absl::statusor absl::strings
  PRIVATE nlohmann_json::nlohmann_json)

# headeye::model: the gaze-shift model, pure C++ on abseil (no gRPC or
# protobuf), so that an engine can evaluate plans and frames in-process.
# The version header from the project's version, so the two cannot drift.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
  ${PROJECT_BINARY_DIR}/model/include/headeye/model/version.h @ONLY)

add_library(headeye_model
  blinks.cc
  clip.cc
  frame.cc
  limits.cc
  live.cc
  numbers.cc
  pitch.cc
  plan.cc
  request.cc
  script.cc
  pursuit.cc
  space.cc
  tables.cc
)
add_library(headeye::model ALIAS headeye_model)
set_target_properties(headeye_model PROPERTIES EXPORT_NAME model)
target_include_directories(headeye_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/model/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Private headers (model/internal/*.h) by their path from the repository
# root; they are not installed (cmake/install.cmake installs include/ only).
target_include_directories(headeye_model PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_model PUBLIC
  absl::status absl::statusor absl::strings absl::cord absl::span)

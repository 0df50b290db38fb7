# headeye::model: the gaze-shift model, pure C++ on abseil (no gRPC or
# protobuf), so that an engine can evaluate plans and frames in-process.
add_library(headeye_model
  blinks.cc
  clip.cc
  frame.cc
  numbers.cc
  pitch.cc
  plan.cc
  request.cc
  script.cc
  tables.cc
)
add_library(headeye::model ALIAS headeye_model)
set_target_properties(headeye_model PROPERTIES EXPORT_NAME model)
target_include_directories(headeye_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Private headers (model/natural.h, model/sorted_lookup.h) by their path
# from the repository root.
target_include_directories(headeye_model PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_model PUBLIC
  absl::status absl::statusor absl::strings absl::cord absl::span)

# headeye::model: the gaze-shift model, pure C++ on abseil (no gRPC or
# protobuf), so that an engine can evaluate plans and frames in-process.
# The version header from the project's version, so the two cannot drift.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
  ${PROJECT_BINARY_DIR}/model/include/headeye/model/version.h @ONLY)

add_library(headeye_model
  blinks.cc
  clip.cc
  coordination.cc
  frame.cc
  life.cc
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
# Frame evaluation is the hot loop of every caller: optimised builds of the
# model use -O3 even where the configuration says -O2 (RelWithDebInfo). It
# changes no result: without -ffast-math or FMA (not in the x86-64 baseline)
# GCC and Clang keep every floating-point operation as written.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(headeye_model PRIVATE
    $<$<CONFIG:RelWithDebInfo,Release>:-O3>)
endif()
target_link_libraries(headeye_model PUBLIC
  absl::status absl::statusor absl::strings absl::cord absl::span)

# headeye::behaviour: gaze behaviours (conversation, idle looking) expanded
# into gaze scripts; pure C++ on the model and abseil, like the model.
add_library(headeye_behaviour
  behaviour.cc
  live.cc
)
add_library(headeye::behaviour ALIAS headeye_behaviour)
set_target_properties(headeye_behaviour PROPERTIES EXPORT_NAME behaviour)
target_include_directories(headeye_behaviour PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The model's generator (model/internal/blinks.h), by its path from the
# repository root; it is compiled into headeye::model.
target_include_directories(headeye_behaviour PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_behaviour PUBLIC headeye::model
  absl::status absl::statusor absl::strings absl::cord)

# headeye::plot: head, eye and gaze curves drawn with cairo (SVG and PNG).
# The cairo target is GLOBAL so tests can decode the PNGs with it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(headeye_plot plot.cc behaviour_marks.cc)
add_library(headeye::plot ALIAS headeye_plot)
set_target_properties(headeye_plot PROPERTIES EXPORT_NAME plot)
target_include_directories(headeye_plot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Its private headers (plot/*.h) by their path from the repository root.
target_include_directories(headeye_plot PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_plot
  PUBLIC headeye::model absl::status absl::statusor absl::strings
  PRIVATE PkgConfig::CAIRO)

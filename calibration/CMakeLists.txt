# The offline calibration library: recordings -> model tables, its report,
# and the recordings simulator. The runtime model never depends on it.
#
# Ceres (libceres-dev, on Eigen) fits equation (4); cairo draws figure 6;
# the model file library (proto/) gives the model file and SHA-256.
find_package(Ceres REQUIRED)
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::CAIRO)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
endif()

add_library(headeye_calibration
  analysis.cc
  bootstrap.cc
  calibrate.cc
  compare.cc
  csv.cc
  figure.cc
  options.cc
  progress.cc
  random.cc
  recordings.cc
  report.cc
  simulate.cc
  trajectory.cc
)
add_library(headeye::calibration ALIAS headeye_calibration)
set_target_properties(headeye_calibration PROPERTIES EXPORT_NAME calibration)
target_include_directories(headeye_calibration
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_calibration
  PUBLIC headeye::model headeye::model_file absl::status absl::statusor
  PRIVATE Ceres::ceres PkgConfig::CAIRO absl::strings absl::str_format
          absl::flat_hash_map)

# Simulate -> calibrate on the paper's model, printing the recovered model's
# differences (the figures docs/calibration.md states).
add_executable(headeye_calibration_round_trip round_trip_main.cc)
target_link_libraries(headeye_calibration_round_trip PRIVATE
  headeye::calibration absl::flags absl::flags_parse)

# The headeye CLI: everything but flag parsing lives in headeye_cli so that
# tests can call RunCli directly.
add_library(headeye_cli
  bvh_writer.cc
  cli.cc
  frame_writer.cc
  gltf_writer.cc
  local_backend.cc
  plot.cc
)
target_include_directories(headeye_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_cli PUBLIC headeye::model absl::statusor absl::strings absl::time)
# Export and plot: TinyGLTF is compiled header-only into gltf_writer.cc (on
# nlohmann-json), so the binary needs no libtinygltf or stb at run time;
# cairo draws the plots (SVG and PNG). GLOBAL so tests can decode PNGs.
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
target_link_libraries(headeye_cli PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO)

# The remote back end and `headeye health`: gRPC to a headeye-server.
find_package(gRPC CONFIG REQUIRED)
add_library(headeye_remote health.cc remote_backend.cc)
target_link_libraries(headeye_remote PUBLIC headeye_cli headeye::wire gRPC::grpc++
  absl::strings absl::time)

add_executable(headeye main.cc)
target_link_libraries(headeye PRIVATE headeye_cli headeye_remote absl::flags absl::flags_parse absl::flags_usage absl::flags_reflection)
install(TARGETS headeye RUNTIME DESTINATION bin)

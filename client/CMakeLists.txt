# The headeye CLI: everything but flag parsing lives in headeye_cli so that
# tests can call RunCli directly.
add_library(headeye_cli
  cli.cc
  frame_writer.cc
  local_backend.cc
)
target_include_directories(headeye_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_cli PUBLIC headeye::model absl::statusor absl::strings absl::time)

add_executable(headeye main.cc)
target_link_libraries(headeye PRIVATE headeye_cli absl::flags absl::flags_parse absl::flags_usage)
install(TARGETS headeye RUNTIME DESTINATION bin)

# What the bench tools share: the server as a child process and the /proc
# readers (server_child.h).
add_library(headeye_bench_support STATIC server_child.cc)
target_include_directories(headeye_bench_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_bench_support PUBLIC absl::status absl::statusor
  absl::strings absl::time)

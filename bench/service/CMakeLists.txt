# headeye_service_bench: N concurrent Synthesize streams over loopback
# against the real headeye-server and a bare gRPC floor server in the same
# tool (see docs/performance.md, "Service").
find_package(gRPC CONFIG REQUIRED)
add_executable(headeye_service_bench service_bench.cc)
target_include_directories(headeye_service_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_service_bench PRIVATE headeye::wire headeye::model headeye_common
  headeye_bench_support
  gRPC::grpc++ absl::flags absl::flags_parse absl::flags_usage absl::strings
  absl::str_format absl::time)
target_compile_definitions(headeye_service_bench PRIVATE
  "HEADEYE_SERVER_PATH=\"$<TARGET_FILE:headeye-server>\"")
add_dependencies(headeye_service_bench headeye-server)

# One Live session of N characters at 60 Hz against SynthesizeScript of the
# same frames (docs/performance.md, "Live").
add_executable(headeye_live_bench live_bench.cc)
target_include_directories(headeye_live_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_live_bench PRIVATE headeye::wire headeye::model
  headeye_bench_support gRPC::grpc++ absl::flags absl::flags_parse
  absl::strings absl::str_format absl::time)
target_compile_definitions(headeye_live_bench PRIVATE
  "HEADEYE_SERVER_PATH=\"$<TARGET_FILE:headeye-server>\"")
add_dependencies(headeye_live_bench headeye-server)

# headeye_fault: load, checking and fault injection against the real
# headeye-server (docs/reliability.md, "Soak and faults"). The library is
# what tests/bench runs briefly; the binary is its command line.
find_package(gRPC CONFIG REQUIRED)
add_library(headeye_fault_lib STATIC fault.cc)
target_include_directories(headeye_fault_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_fault_lib PUBLIC headeye::wire headeye::model
  headeye_bench_support gRPC::grpc++ absl::status absl::statusor absl::strings
  absl::str_format absl::time)
add_executable(headeye_fault fault_main.cc)
target_link_libraries(headeye_fault PRIVATE headeye_fault_lib headeye_common
  absl::flags absl::flags_parse absl::flags_usage)
target_compile_definitions(headeye_fault PRIVATE
  "HEADEYE_SERVER_PATH=\"$<TARGET_FILE:headeye-server>\"")
add_dependencies(headeye_fault headeye-server)

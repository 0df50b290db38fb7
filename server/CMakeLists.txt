# headeye-server: everything but flags and signals lives in headeye_server
# so tests and the bench can run the same server in-process.
find_package(gRPC CONFIG REQUIRED)
# civetweb serves the Prometheus endpoint. Its CMake package config names
# files Debian does not ship (the civetweb binary), so find the library.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)

add_library(headeye_server
  live_stream.cc
  log.cc
  metrics.cc
  model_registry.cc
  server.cc
  server_options.cc
  service.cc
)
add_library(headeye::server ALIAS headeye_server)
target_include_directories(headeye_server PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(headeye_server SYSTEM PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_compile_definitions(headeye_server PRIVATE
  HEADEYE_VERSION="${PROJECT_VERSION}")
target_link_libraries(headeye_server
  PUBLIC headeye::wire headeye_behaviour_wire headeye::model headeye::model_file headeye_common gRPC::grpc++ spdlog::spdlog
         absl::status absl::statusor absl::strings absl::time
  PRIVATE headeye_health_proto gRPC::grpc++_reflection ${CIVETWEB_LIBRARY})

add_executable(headeye-server main.cc)
target_link_libraries(headeye-server PRIVATE headeye_server
  absl::flags absl::flags_parse absl::flags_usage)
install(TARGETS headeye-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

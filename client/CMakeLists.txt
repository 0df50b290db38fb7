# headeye::client: the model in-process or a headeye-server over gRPC behind
# one interface, with resume and deadlines. headeye_wire and the health stubs
# are private to it.
find_package(gRPC CONFIG REQUIRED)
add_library(headeye_client
  health.cc
  live_session.cc
  local_client.cc
  remote_client.cc
)
add_library(headeye::client ALIAS headeye_client)
set_target_properties(headeye_client PROPERTIES EXPORT_NAME client)
target_include_directories(headeye_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(headeye_client
  PUBLIC headeye::model headeye::behaviour gRPC::grpc++ absl::status
    absl::statusor absl::time
  PRIVATE headeye_wire headeye_health_proto absl::strings)

# The headeye CLI: everything but flag parsing lives in headeye_cli so tests
# can call RunCli directly; each command is one file under cli/commands/,
# registered in the table of cli/commands.cc.
if(HEADEYE_BUILD_CLI)
  add_library(headeye_cli STATIC
    cli/cli.cc
    cli/clip.cc
    cli/commands.cc
    cli/commands/behave_command.cc
    cli/commands/health_command.cc
    cli/commands/live_command.cc
    cli/commands/models_command.cc
    cli/commands/plan_command.cc
    cli/commands/plot_command.cc
    cli/commands/script_command.cc
    cli/commands/synth_command.cc
  )
  target_include_directories(headeye_cli PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(headeye_cli PUBLIC headeye::client headeye::export
    headeye_wire headeye_behaviour_wire headeye::strict_json headeye::model_file headeye_common
    absl::statusor
    absl::strings absl::time)
  if(HEADEYE_BUILD_PLOT)
    target_link_libraries(headeye_cli PUBLIC headeye::plot)
    target_compile_definitions(headeye_cli PRIVATE HEADEYE_HAVE_PLOT=1)
  endif()
  # calibrate and simulate-recordings; without the library the commands
  # report that they were not built.
  if(HEADEYE_BUILD_CALIBRATION)
    target_sources(headeye_cli PRIVATE cli/calibration_commands.cc)
    target_link_libraries(headeye_cli PUBLIC headeye_calibration)
    target_compile_definitions(headeye_cli PRIVATE HEADEYE_HAVE_CALIBRATION=1)
  endif()

  add_executable(headeye cli/main.cc)
  target_link_libraries(headeye PRIVATE headeye_cli gRPC::gpr absl::flags
    absl::flags_usage absl::flags_reflection)
  install(TARGETS headeye RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  add_subdirectory(view)  # view and play: their sources, the page, its install.
endif()

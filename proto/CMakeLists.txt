# The generated headeye.v1 library (C++ messages and gRPC stubs) and
# headeye_wire, the one place where proto and model types meet.
#
# Debian 12: gRPC's CMake config needs protobuf-compiler-grpc (the plugins)
# and libprotobuf-dev, which libgrpc++-dev does not pull in; scripts/setup.sh
# installs both.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(HEADEYE_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(HEADEYE_PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)

# headeye_protoc(<out-var> <file.proto>...): C++ messages and gRPC stubs of
# the given files (relative to this directory) into HEADEYE_PROTO_GEN_DIR.
function(headeye_protoc out_var)
  set(sources)
  foreach(proto IN LISTS ARGN)
    string(REGEX REPLACE "\\.proto$" "" stem ${proto})
    set(outputs
      ${HEADEYE_PROTO_GEN_DIR}/${stem}.pb.cc
      ${HEADEYE_PROTO_GEN_DIR}/${stem}.pb.h
      ${HEADEYE_PROTO_GEN_DIR}/${stem}.grpc.pb.cc
      ${HEADEYE_PROTO_GEN_DIR}/${stem}.grpc.pb.h)
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${HEADEYE_PROTO_GEN_DIR}
      COMMAND protobuf::protoc
        -I ${HEADEYE_PROTO_DIR}
        --cpp_out=${HEADEYE_PROTO_GEN_DIR}
        --grpc_out=${HEADEYE_PROTO_GEN_DIR}
        --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
        ${proto}
      DEPENDS ${HEADEYE_PROTO_DIR}/${proto} protobuf::protoc gRPC::grpc_cpp_plugin
      WORKING_DIRECTORY ${HEADEYE_PROTO_DIR}
      COMMENT "protoc ${proto} (C++ and gRPC)"
      VERBATIM)
    list(APPEND sources ${outputs})
  endforeach()
  set(${out_var} ${sources} PARENT_SCOPE)
endfunction()

# headeye::proto: the headeye.v1 messages and stubs, for clients that talk
# to the server with the raw gRPC API (installed with its headers as
# headeye/v1/headeye.pb.h and headeye/v1/headeye.grpc.pb.h).
set(HEADEYE_PROTO_FILES headeye/v1/headeye.proto)
headeye_protoc(headeye_proto_sources ${HEADEYE_PROTO_FILES})
add_library(headeye_proto ${headeye_proto_sources})
add_library(headeye::proto ALIAS headeye_proto)
set_target_properties(headeye_proto PROPERTIES EXPORT_NAME proto)
# Generated code is not ours to fix; keep -Werror from turning a protoc
# upgrade into a build break.
target_compile_options(headeye_proto PRIVATE -Wno-error)
target_include_directories(headeye_proto SYSTEM PUBLIC
  $<BUILD_INTERFACE:${HEADEYE_PROTO_GEN_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(headeye_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# gRPC's health protocol, for the client's health check (the server uses
# gRPC's built-in service). Private: its header path would clash with
# other copies of grpc/health/v1/health.proto in a user's build.
headeye_protoc(headeye_health_sources grpc/health/v1/health.proto)
add_library(headeye_health_proto ${headeye_health_sources})
target_compile_options(headeye_health_proto PRIVATE -Wno-error)
target_include_directories(headeye_health_proto SYSTEM PUBLIC
  $<BUILD_INTERFACE:${HEADEYE_PROTO_GEN_DIR}>)
target_link_libraries(headeye_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# Python messages and stubs for examples/python (protoc + grpc_python_plugin),
# generated into the build tree, never committed. They live under
# python/headeye/v1 only, so putting python/ on sys.path cannot shadow the
# real grpc package (the health stubs are not generated for Python).
set(HEADEYE_PYTHON_STUB_DIR ${CMAKE_CURRENT_BINARY_DIR}/python
    CACHE INTERNAL "Where the headeye.v1 Python stubs are generated")
add_custom_command(
  OUTPUT ${HEADEYE_PYTHON_STUB_DIR}/headeye/v1/headeye_pb2.py
         ${HEADEYE_PYTHON_STUB_DIR}/headeye/v1/headeye_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HEADEYE_PYTHON_STUB_DIR}
  COMMAND protobuf::protoc
    -I ${HEADEYE_PROTO_DIR}
    --python_out=${HEADEYE_PYTHON_STUB_DIR}
    --grpc_python_out=${HEADEYE_PYTHON_STUB_DIR}
    --plugin=protoc-gen-grpc_python=$<TARGET_FILE:gRPC::grpc_python_plugin>
    headeye/v1/headeye.proto
  DEPENDS ${HEADEYE_PROTO_DIR}/headeye/v1/headeye.proto protobuf::protoc
          gRPC::grpc_python_plugin
  WORKING_DIRECTORY ${HEADEYE_PROTO_DIR}
  COMMENT "protoc headeye.proto (Python and gRPC)"
  VERBATIM)
add_custom_target(headeye_python_stubs
  DEPENDS ${HEADEYE_PYTHON_STUB_DIR}/headeye/v1/headeye_pb2.py
          ${HEADEYE_PYTHON_STUB_DIR}/headeye/v1/headeye_pb2_grpc.py)

if(HEADEYE_BUILD_PYTHON_STUBS)
  set_target_properties(headeye_python_stubs PROPERTIES EXCLUDE_FROM_ALL OFF)
endif()

# Conversions between headeye.v1 and the model, shared by server and client
# (internal: exported only because the static client library links it).
add_library(headeye_wire wire.cc frame_encoder.cc live_wire.cc)
add_library(headeye::wire ALIAS headeye_wire)
set_target_properties(headeye_wire PROPERTIES EXPORT_NAME wire)
target_include_directories(headeye_wire PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_wire PUBLIC headeye::proto headeye::model
  headeye::behaviour absl::status absl::statusor absl::strings)

# Behaviour requests on the wire, for the server and the CLI (not installed:
# only executables link it).
add_library(headeye_behaviour_wire behaviour_wire.cc)
target_include_directories(headeye_behaviour_wire PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_behaviour_wire PUBLIC headeye_wire headeye::behaviour)

# Model files (headeye.v1.ModelFile as proto3 JSON): messages only, no gRPC,
# so the CLI's local mode and offline tools need not link the service stubs.
# The SHA-256 of files and recordings comes from OpenSSL's libcrypto.
find_package(OpenSSL REQUIRED)
set(HEADEYE_MODEL_FILE_OUTPUTS
  ${HEADEYE_PROTO_GEN_DIR}/headeye/v1/model_file.pb.cc
  ${HEADEYE_PROTO_GEN_DIR}/headeye/v1/model_file.pb.h)
add_custom_command(
  OUTPUT ${HEADEYE_MODEL_FILE_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HEADEYE_PROTO_GEN_DIR}
  COMMAND protobuf::protoc
    -I ${HEADEYE_PROTO_DIR}
    --cpp_out=${HEADEYE_PROTO_GEN_DIR}
    headeye/v1/model_file.proto
  DEPENDS ${HEADEYE_PROTO_DIR}/headeye/v1/model_file.proto protobuf::protoc
  WORKING_DIRECTORY ${HEADEYE_PROTO_DIR}
  COMMENT "protoc model_file.proto (C++)"
  VERBATIM)
add_library(headeye_model_file_proto ${HEADEYE_MODEL_FILE_OUTPUTS})
target_compile_options(headeye_model_file_proto PRIVATE -Wno-error)
target_include_directories(headeye_model_file_proto SYSTEM PUBLIC
  $<BUILD_INTERFACE:${HEADEYE_PROTO_GEN_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(headeye_model_file_proto PROPERTIES
  EXPORT_NAME model_file_proto)
target_link_libraries(headeye_model_file_proto PUBLIC protobuf::libprotobuf)

add_library(headeye_model_file model_file.cc)
add_library(headeye::model_file ALIAS headeye_model_file)
# Installed as include/headeye/proto/model_file.h: "proto/model_file.h" in
# the build tree, "headeye/proto/model_file.h" for installed consumers.
target_include_directories(headeye_model_file PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(headeye_model_file PROPERTIES EXPORT_NAME model_file)
target_link_libraries(headeye_model_file
  PUBLIC headeye_model_file_proto headeye::model absl::status absl::statusor
  PRIVATE OpenSSL::Crypto absl::strings absl::cord)

# Writes models/paper.json (the paper's tables as a model file); the model
# file test checks the committed file is byte for byte what this writes.
add_executable(headeye_write_paper_model write_paper_model.cc)
target_link_libraries(headeye_write_paper_model PRIVATE headeye_model_file)

# Strict JSON in front of protobuf's JSON parser (trailing commas, single
# quotes, repeated keys and fields given in both spellings are refused,
# naming line:column and the field path), for the CLI and the server.
add_library(headeye_strict_json strict_json.cc)
add_library(headeye::strict_json ALIAS headeye_strict_json)
set_target_properties(headeye_strict_json PROPERTIES EXPORT_NAME strict_json)
target_include_directories(headeye_strict_json PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_strict_json PUBLIC protobuf::libprotobuf
  headeye::model absl::status PRIVATE absl::strings absl::cord)

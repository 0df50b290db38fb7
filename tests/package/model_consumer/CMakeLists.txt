# An engine's build that wants the model alone, outside the headeye tree.
# consumer_test.sh configures it with CMAKE_DISABLE_FIND_PACKAGE_Protobuf,
# _gRPC and _OpenSSL set, so any attempt of the package to find one of them
# (find_package with REQUIRED, as a required component's dependencies are
# found) stops the configure.
cmake_minimum_required(VERSION 3.25)
project(headeye_model_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(headeye 0.1 REQUIRED COMPONENTS model)
# Asking for the model loads the model: no other component's targets, and
# none of the RPC stack's.
foreach(target headeye::proto headeye::model_file headeye::client headeye::export
               headeye::plot headeye::calibration protobuf::libprotobuf
               gRPC::grpc++ OpenSSL::Crypto)
  if(TARGET ${target})
    message(FATAL_ERROR "find_package(headeye COMPONENTS model) defined ${target}")
  endif()
endforeach()
add_executable(headeye_model_consumer model_consumer.cc)
target_compile_options(headeye_model_consumer PRIVATE -Wall -Wextra -Werror)
target_link_libraries(headeye_model_consumer PRIVATE headeye::model)

# An engine's build that wants behaviours, outside the headeye tree: the
# behaviour component (and the model it needs) with the RPC stack
# unfindable, as for model_consumer.
cmake_minimum_required(VERSION 3.25)
project(headeye_behaviour_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(headeye 0.1 REQUIRED COMPONENTS behaviour)
foreach(target headeye::proto headeye::client protobuf::libprotobuf gRPC::grpc++)
  if(TARGET ${target})
    message(FATAL_ERROR "find_package(headeye COMPONENTS behaviour) defined ${target}")
  endif()
endforeach()
add_executable(headeye_behaviour_consumer behaviour_consumer.cc)
target_compile_options(headeye_behaviour_consumer PRIVATE -Wall -Wextra -Werror)
target_link_libraries(headeye_behaviour_consumer PRIVATE headeye::behaviour)

# A game backend's build, outside the headeye tree: only find_package.
cmake_minimum_required(VERSION 3.25)
project(headeye_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(headeye 0.1 REQUIRED COMPONENTS model proto model_file client export plot)
add_executable(headeye_consumer consumer.cc)
target_compile_options(headeye_consumer PRIVATE -Wall -Wextra -Werror)
target_link_libraries(headeye_consumer PRIVATE
  headeye::model headeye::client headeye::export headeye::plot headeye::proto headeye::model_file)

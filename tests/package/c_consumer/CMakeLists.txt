# A C program's build, outside the headeye tree, that wants the C API alone:
# find_package(headeye COMPONENTS c) and headeye::c, in a project whose only
# language is C.
cmake_minimum_required(VERSION 3.25)
project(headeye_c_consumer LANGUAGES C)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
find_package(headeye 0.1 REQUIRED COMPONENTS c)
add_executable(headeye_c_consumer c_consumer.c)
target_compile_options(headeye_c_consumer PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(headeye_c_consumer PRIVATE headeye::c)

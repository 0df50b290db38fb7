# headeye: head and eye animation for game characters' gaze shifts.
#
# Libraries a game backend links (installed as one CMake package,
# find_package(headeye) then headeye::model, headeye::behaviour, headeye::client, headeye::export,
# headeye::plot, headeye::proto), the server headeye-server and the CLI
# headeye, which are thin users of them. Options choose the parts to build;
# see README.md, "Developing".
cmake_minimum_required(VERSION 3.25)
project(headeye VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Choices that are only the project's to make when it is the build, not when
# a parent project adds it with add_subdirectory or FetchContent.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
endif()

option(HEADEYE_BUILD_CLIENT "Build headeye::client (gRPC client library)" ON)
option(HEADEYE_BUILD_C_API "Build headeye::c, the C API shared library libheadeye_c" ON)
option(HEADEYE_BUILD_EXPORT "Build headeye::export (csv, jsonl, glTF, GLB, BVH writers)" ON)
option(HEADEYE_BUILD_PLOT "Build headeye::plot (cairo SVG/PNG plots)" ON)
option(HEADEYE_BUILD_SERVER "Build headeye-server" ON)
option(HEADEYE_BUILD_CLI "Build the headeye CLI (needs client and export; plot optional)" ON)
option(HEADEYE_BUILD_CALIBRATION "Build headeye::calibration, the offline calibration library (needs Ceres and cairo)" ON)
option(HEADEYE_BUILD_PYTHON_STUBS "Generate the Python stubs for examples/python" ${PROJECT_IS_TOP_LEVEL})
option(HEADEYE_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(HEADEYE_BUILD_BENCHMARKS "Build the Google Benchmark targets and bench tools" ${PROJECT_IS_TOP_LEVEL})
option(HEADEYE_WERROR "Treat warnings in the project's own code as errors" ${PROJECT_IS_TOP_LEVEL})
option(HEADEYE_INSTALL "Install the libraries, headers, protos and CMake package" ON)
# libFuzzer targets under fuzz/ (clang only: CC=clang-14 CXX=clang++-14 in a
# build directory of their own; scripts/fuzz.sh does it).
option(HEADEYE_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
set(HEADEYE_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")

if(HEADEYE_BUILD_CLI AND NOT (HEADEYE_BUILD_CLIENT AND HEADEYE_BUILD_EXPORT))
  message(FATAL_ERROR "HEADEYE_BUILD_CLI needs HEADEYE_BUILD_CLIENT and HEADEYE_BUILD_EXPORT")
endif()
if(HEADEYE_BUILD_TESTS AND NOT (HEADEYE_BUILD_CLI AND HEADEYE_BUILD_SERVER AND HEADEYE_BUILD_PLOT))
  message(FATAL_ERROR "HEADEYE_BUILD_TESTS needs the server, the CLI and the plot library")
endif()

add_compile_options(-Wall -Wextra)
if(HEADEYE_WERROR)
  add_compile_options(-Werror)
endif()
if(HEADEYE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HEADEYE_BUILD_FUZZERS needs clang (CXX=clang++-14)")
  endif()
  # Coverage and sanitizers for every library the fuzz targets reach; the
  # targets themselves add libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HEADEYE_SANITIZE)
  add_compile_options(-fsanitize=${HEADEYE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HEADEYE_SANITIZE})
  if(HEADEYE_SANITIZE MATCHES "thread")
    # GCC 12 warns (-Wtsan) that TSan cannot see atomic_thread_fence, which
    # Debian's abseil headers use; that warning is about the system headers,
    # not our code, and must not stop the build.
    add_compile_options(-Wno-error=tsan)
  endif()
endif()

include(GNUInstallDirs)
find_package(absl REQUIRED)
if(HEADEYE_BUILD_SERVER)
  find_package(fmt REQUIRED)
  find_package(spdlog REQUIRED)
endif()
if(HEADEYE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(HEADEYE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(behaviour)
add_subdirectory(proto)
if(HEADEYE_BUILD_C_API)
  add_subdirectory(capi)
endif()
if(HEADEYE_BUILD_EXPORT)
  add_subdirectory(export)
endif()
if(HEADEYE_BUILD_PLOT)
  add_subdirectory(plot)
endif()
if(HEADEYE_BUILD_CLIENT)
  add_subdirectory(client)
endif()
if(HEADEYE_BUILD_SERVER)
  add_subdirectory(server)
endif()
if(HEADEYE_BUILD_CALIBRATION)
  add_subdirectory(calibration)
endif()
if(HEADEYE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HEADEYE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(HEADEYE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(HEADEYE_INSTALL)
  include(cmake/install.cmake)
endif()

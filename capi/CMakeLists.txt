# headeye::c: the C API (include/headeye/c/headeye.h) as the shared library
# libheadeye_c, for engines and languages that load a C library (Unity
# through bindings/csharp). The model, the wire conversions and the model
# file reader are built into it and hidden: it exports only the headeye_*
# functions, so its copies cannot clash with the C++ libraries' symbols.
# One limit remains: protobuf keeps one registry of generated messages per
# process and aborts when a .proto file registers twice, so a process that
# links headeye's protobuf libraries (headeye::proto, model_file, client)
# must not also load libheadeye_c (use the C++ API there).
#
# The project's static libraries are built as position-dependent code for
# its executables (where position-independent code would stop the compiler
# inlining their exported functions). A shared library needs
# position-independent code, so the sources of the libraries it contains
# are compiled a second time here, each with its own library's include
# directories, definitions and options, into object libraries linked only
# into libheadeye_c.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)

# _headeye_c_collect(<target>): appends <target> and the project's static
# libraries it links, transitively, to headeye_c_libraries, and everything
# else they link (imported targets, system libraries) to headeye_c_external,
# so that a library added to the model or the wire is picked up here too.
set(headeye_c_libraries)
set(headeye_c_external)
function(_headeye_c_collect target)
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  if(target IN_LIST headeye_c_libraries)
    return()
  endif()
  list(APPEND headeye_c_libraries ${target})
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(item IN LISTS links)
    if(item MATCHES "^\\$<LINK_ONLY:(.*)>$")
      set(item ${CMAKE_MATCH_1})
    endif()
    if(TARGET ${item})
      get_target_property(imported ${item} IMPORTED)
      get_target_property(type ${item} TYPE)
      if(NOT imported AND type STREQUAL "STATIC_LIBRARY")
        _headeye_c_collect(${item})
        continue()
      endif()
    endif()
    if(item AND NOT item MATCHES "^\\$<")
      list(APPEND headeye_c_external ${item})
    endif()
  endforeach()
  set(headeye_c_libraries ${headeye_c_libraries} PARENT_SCOPE)
  set(headeye_c_external ${headeye_c_external} PARENT_SCOPE)
endfunction()
_headeye_c_collect(headeye_wire)
_headeye_c_collect(headeye_model_file)
_headeye_c_collect(headeye_strict_json)
list(REMOVE_DUPLICATES headeye_c_external)

set(headeye_c_objects)
foreach(library IN LISTS headeye_c_libraries)
  get_target_property(sources ${library} SOURCES)
  get_target_property(source_dir ${library} SOURCE_DIR)
  list(TRANSFORM sources PREPEND ${source_dir}/ REGEX "^[^/]")
  set(objects headeye_c_${library}_pic)
  add_library(${objects} OBJECT ${sources})
  set_target_properties(${objects} PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${objects} SYSTEM PRIVATE
    $<TARGET_PROPERTY:${library},INCLUDE_DIRECTORIES>)
  target_compile_definitions(${objects} PRIVATE
    $<TARGET_PROPERTY:${library},COMPILE_DEFINITIONS>)
  target_compile_options(${objects} PRIVATE
    $<TARGET_PROPERTY:${library},COMPILE_OPTIONS>)
  # The generated protobuf sources come from custom commands of proto/.
  add_dependencies(${objects} headeye_proto headeye_model_file_proto)
  list(APPEND headeye_c_objects $<TARGET_OBJECTS:${objects}>)
endforeach()

add_library(headeye_c SHARED headeye_c.cc ${headeye_c_objects})
add_library(headeye::c ALIAS headeye_c)
set_target_properties(headeye_c PROPERTIES
  EXPORT_NAME c
  OUTPUT_NAME headeye_c
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(headeye_c PRIVATE HEADEYE_C_BUILDING)
target_include_directories(headeye_c
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${PROJECT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/model/include)
target_include_directories(headeye_c SYSTEM PRIVATE ${PROJECT_BINARY_DIR}/proto/gen)
add_dependencies(headeye_c headeye_proto headeye_model_file_proto)
target_link_libraries(headeye_c PRIVATE ${headeye_c_external})
target_link_options(headeye_c PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/headeye_c.map)
# Every symbol resolved at link time, except in sanitizer builds, whose
# runtime the executable brings.
if(NOT HEADEYE_SANITIZE AND NOT HEADEYE_BUILD_FUZZERS)
  target_link_options(headeye_c PRIVATE -Wl,--no-undefined)
endif()
set_property(TARGET headeye_c APPEND PROPERTY LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/headeye_c.map)

# Internal helpers shared by the programs (headeye, headeye-server, the
# benches): atomic output files, --help and flag spellings, the heap's
# retention. Not installed.
add_library(headeye_common STATIC atomic_file.cc heap.cc)
target_include_directories(headeye_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(headeye_common PUBLIC absl::status absl::statusor absl::strings)

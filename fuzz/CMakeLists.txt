# libFuzzer targets (HEADEYE_BUILD_FUZZERS, clang only): what the server does
# with request and script bytes, the model-tables validation, model files
# the calibration recordings parser and the exports' rig files. scripts/fuzz.sh builds and runs
# them; seed corpora are in corpus/<name>/, dictionaries in <name>.dict.
function(headeye_fuzzer name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

headeye_fuzzer(headeye_request_fuzzer request_fuzzer.cc headeye::wire headeye::model)
headeye_fuzzer(headeye_tables_fuzzer tables_fuzzer.cc headeye::model)
headeye_fuzzer(headeye_script_fuzzer script_fuzzer.cc headeye::wire headeye::model)
headeye_fuzzer(headeye_model_file_fuzzer model_file_fuzzer.cc
  headeye::model_file headeye::model)
if(HEADEYE_BUILD_EXPORT)
  headeye_fuzzer(headeye_rig_file_fuzzer rig_file_fuzzer.cc headeye::export
    headeye::model)
endif()
if(HEADEYE_BUILD_C_API)
  headeye_fuzzer(headeye_capi_fuzzer capi_fuzzer.cc headeye::c headeye::model)
endif()
if(HEADEYE_BUILD_CALIBRATION)
  # The parser is in the calibration library, which links Ceres and cairo
  # (uninstrumented; the parser does not reach them).
  headeye_fuzzer(headeye_recordings_fuzzer recordings_fuzzer.cc
    headeye::calibration)
endif()

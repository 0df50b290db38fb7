# headeye_model_bench: frames per second of the model in every mode, beside
# the same closed form as a bare loop, and of gaze scripts beside the single
# shift (see docs/performance.md, "Model").
# clip_bench.cc puts Clip::Evaluate beside the functions it replaces.
add_executable(headeye_model_bench model_bench.cc script_bench.cc clip_bench.cc
  space_bench.cc)
target_include_directories(headeye_model_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_model_bench PRIVATE headeye::model benchmark::benchmark)

# headeye_natural_main_sequence: NATURAL's saccades measured on the curves,
# printed beside the human main sequence (the table in docs/model.md).
add_executable(headeye_natural_main_sequence natural_main_sequence.cc)
target_include_directories(headeye_natural_main_sequence PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_natural_main_sequence PRIVATE headeye::model)

# headeye_behaviour_bench: a live session's ticks through the model's
# LiveSession beside LiveBehaviourSession on the same targets, and with every
# character in a conversation (see docs/performance.md, "Live").
add_executable(headeye_behaviour_bench live_behaviour_bench.cc)
target_include_directories(headeye_behaviour_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(headeye_behaviour_bench PRIVATE headeye::behaviour
  headeye::model benchmark::benchmark)

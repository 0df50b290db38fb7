# The bench tools that check something (headeye_fault) run briefly, so they
# cannot rot; the long runs are in docs/reliability.md.
headeye_test(headeye_fault_test LABEL bench SOURCES fault_test.cc
  LIBS headeye_fault_lib headeye::wire TIMEOUT 120)

# The command line itself: a short run with one SIGKILL and restart.
add_test(NAME bench.headeye_fault_cli
  COMMAND headeye_fault --streams=4 --duration=2s --fault=sigkill --faults=1
    --progress=false)
set_tests_properties(bench.headeye_fault_cli PROPERTIES LABELS bench TIMEOUT 60)

#!/usr/bin/env bash
# The bounded sanitizer job, run by scripts/test.sh (CI) after the release
# suites. Two builds, each of only what its suites need:
#
#   asan  build-asan/ (the asan preset: Debug, -fsanitize=address,undefined):
#         the server, the CLI, and the model, wire-layer and server suites
#         (ctest labels model, proto, server) and the export writers' suite
#         (in-process and through the CLI; the consumers in Node and
#         Blender are left to the full run), with the asan test preset's
#         environment: LSan suppressions for system libraries only, UBSan
#         halting on the first report.
#   tsan  build-tsan/ (the tsan preset: Debug, -fsanitize=thread): the
#         server and the server suites, with tests/sanitizers/tsan.supp for
#         Debian's uninstrumented gRPC, abseil and protobuf only, so a race
#         in the project's code fails the job.
#
# Both test presets set HEADEYE_TEST_TIME_SCALE, by which tests that time
# the server (a shutdown grace) stretch their durations.
#
#   scripts/sanitizers.sh            both
#   scripts/sanitizers.sh asan       one of them
#
# The full ASan run of every suite is `cmake --preset asan && cmake --build
# --preset asan && ctest --preset asan` (much slower).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(asan tsan)

server_suites=(headeye-server headeye_service_test headeye_shutdown_test
  headeye_in_process_test headeye_server_options_test headeye_limits_test
  headeye_logs_test headeye_metrics_test headeye_tls_test
  headeye_script_service_test headeye_models_test)

for job in "${jobs[@]}"; do
  start=$(date +%s)
  case "$job" in
    asan)
      cmake --preset asan -G Ninja >/dev/null
      cmake --build build-asan -j2 --target headeye headeye_model_test \
        headeye_wire_test export_writers_test "${server_suites[@]}"
      # The export label but for the consumers' suites (tests/export/
      # consumers_test.cc), so a new writer test is in without a change here.
      ctest --preset asan -L '^(model|proto|server|export)$' --timeout 900 \
        -E '^export\.(Cases/ConsumersTest|ScriptConsumersTest|BlenderImportTest|RemoteExportTest)\.'
      ;;
    tsan)
      cmake --preset tsan -G Ninja >/dev/null
      cmake --build build-tsan -j2 --target headeye "${server_suites[@]}"
      ctest --preset tsan --timeout 900
      ;;
    *)
      echo "sanitizers: unknown job '$job' (asan or tsan)" >&2
      exit 2
      ;;
  esac
  echo "sanitizers: $job done in $(( $(date +%s) - start )) s"
done

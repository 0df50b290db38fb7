#!/usr/bin/env bash
# The bounded sanitizer job for CI: an ASan + UBSan build (the asan preset's
# build-asan/, Debug, -fsanitize=address,undefined) of the model, the wire
# layer and the server, and their suites (ctest labels model, proto and
# server) with the asan test preset's environment (LSan suppressions for
# system libraries only, UBSan halting on the first report). The full run
# is `cmake --preset asan && cmake --build --preset asan && ctest --preset
# asan` (every suite; much slower).
#
#   scripts/sanitizers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
cmake --preset asan -G Ninja >/dev/null
cmake --build build-asan -j2 --target headeye-server headeye \
  headeye_model_test headeye_wire_test headeye_service_test \
  headeye_shutdown_test headeye_in_process_test headeye_server_options_test \
  headeye_limits_test headeye_logs_test headeye_metrics_test headeye_tls_test \
  headeye_script_service_test headeye_models_test
ctest --preset asan -L '^(model|proto|server)$' --timeout 900
echo "sanitizers: done in $(( $(date +%s) - start )) s"

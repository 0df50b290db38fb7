#!/usr/bin/env bash
# Runs every test from a fresh checkout: installs what is missing, checks
# the C++ is clang-formatted (scripts/check-format.sh) and the protos keep
# the v1 wire contract (scripts/check-proto-compat.sh), builds,
# runs the GoogleTest/ctest suites (unit, CLI, integration against the real
# server, consumers of the exported files), builds the container image and
# serves from it (deploy/test-image.sh), then runs the bounded sanitizer
# job (scripts/sanitizers.sh: the model, wire and server suites under
# ASan + UBSan, the server suites under TSan) and every libFuzzer target for
# a bounded time (scripts/fuzz.sh, FUZZ_SECONDS each, 10 by default here;
# the long runs are in docs/reliability.md).
#
# HEADEYE_SKIP_IMAGE_TEST=1, HEADEYE_SKIP_SANITIZERS=1 or
# HEADEYE_SKIP_FUZZ=1 leave a part out (for a quick local run; CI runs
# everything).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/check-format.sh
scripts/check-proto-compat.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j2 --timeout 600)
if [ "${HEADEYE_SKIP_IMAGE_TEST:-0}" != 1 ]; then
  deploy/test-image.sh
fi
if [ "${HEADEYE_SKIP_SANITIZERS:-0}" != 1 ]; then
  scripts/sanitizers.sh
fi
if [ "${HEADEYE_SKIP_FUZZ:-0}" != 1 ]; then
  FUZZ_SECONDS="${FUZZ_SECONDS:-10}" scripts/fuzz.sh
fi

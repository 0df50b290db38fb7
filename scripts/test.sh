#!/usr/bin/env bash
# Runs every test from a fresh checkout: installs what is missing, builds,
# runs the GoogleTest/ctest suites (unit, CLI, integration against the real
# server, consumers of the exported files), builds the container image and
# serves from it (deploy/test-image.sh), then runs the bounded sanitizer
# job (scripts/sanitizers.sh: the model, wire and server suites under
# ASan + UBSan, the server suites under TSan).
#
# HEADEYE_SKIP_IMAGE_TEST=1 or HEADEYE_SKIP_SANITIZERS=1 leave a part out
# (for a quick local run; CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j2 --timeout 600)
if [ "${HEADEYE_SKIP_IMAGE_TEST:-0}" != 1 ]; then
  deploy/test-image.sh
fi
if [ "${HEADEYE_SKIP_SANITIZERS:-0}" != 1 ]; then
  scripts/sanitizers.sh
fi

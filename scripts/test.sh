#!/usr/bin/env bash
# Runs every test from a fresh checkout: installs what is missing, builds,
# runs the GoogleTest/ctest suites (unit, CLI, integration against the real
# server, consumers of the exported files), then builds the container image
# and serves from it (deploy/test-image.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j2 --timeout 600)
if [ "${HEADEYE_SKIP_IMAGE_TEST:-0}" != 1 ]; then
  deploy/test-image.sh
fi

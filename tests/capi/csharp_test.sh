#!/usr/bin/env bash
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# csharp_test.sh MCS MONO HEADEYE LIBDIR SOURCE_DIR
# Compiles bindings/csharp/Headeye.cs with tests/capi/HeadeyeTest.cs (mcs,
# warnings as errors) and runs it under mono, with libheadeye_c found in
# LIBDIR through LD_LIBRARY_PATH as DllImport("headeye_c") looks it up,
# against the frames the CLI (HEADEYE) writes for the same scripts (every
# field, --all-channels, so the per-eye, target and lid fields too): three
# scripts in the three modes, and one with a model file of its own (the
# paper's tables with a narrower oculomotor range). Exits non-zero, saying
# which case failed, if any does.
set -euo pipefail
mcs=$1 mono=$2 headeye=$3 libdir=$4 source_dir=$5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$mcs" -warnaserror -langversion:7 -out:"$work/HeadeyeTest.exe" \
  "$source_dir/bindings/csharp/Headeye.cs" "$source_dir/tests/capi/HeadeyeTest.cs"

sed -e 's/"oculomotor_range_deg": 50/"oculomotor_range_deg": 35/' \
    -e 's/"name": "paper"/"name": "narrow"/' \
    "$source_dir/models/paper.json" >"$work/narrow.json"
grep -q '"oculomotor_range_deg": 35' "$work/narrow.json" ||
  { echo "csharp_test: could not make the narrow model"; exit 1; }

# run NAME SCRIPT [MODEL]
run() {
  local name=$1 script=$2 model=${3:-}
  echo "csharp_test: $name"
  "$headeye" script "$script" --local --format csv --all-channels ${model:+--model "$model"} \
    >"$work/$name.csv"
  LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
    "$mono" --debug "$work/HeadeyeTest.exe" "$script" "$work/$name.csv" ${model:+"$model"} ||
    { echo "csharp_test: $name failed"; exit 1; }
}
run natural "$source_dir/examples/scripts/npc-look-around.json"
run paper_blinks "$source_dir/tests/capi/scripts/paper_blinks.json"
run gaze_locked "$source_dir/tests/capi/scripts/gaze_locked.json"
run narrow_model "$source_dir/tests/capi/scripts/gaze_locked.json" "$work/narrow.json"
echo "csharp_test: ok"

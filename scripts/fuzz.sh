#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang-14, ASan and UBSan in
# build-fuzz/ and runs each for a bounded time (CI-friendly), one after the
# other, with its seeds (fuzz/corpus/<name>/) and dictionary (fuzz/<name>.dict)
# if it has one. A crash stops the script with its input under
# build-fuzz/artifacts/<target>/; add that input to fuzz/corpus/<name>/ and a
# regression test when fixing it.
#
#   scripts/fuzz.sh                  every target, 30 s each
#   FUZZ_SECONDS=600 scripts/fuzz.sh
#   FUZZ_RUNS=10000000 scripts/fuzz.sh headeye_request_fuzzer
#                                    a fixed number of executions instead
#   FUZZ_RSS_LIMIT_MB=4096 ...       libFuzzer's resident-memory limit
#                                    (default 2048). Long runs need more:
#                                    ASan's quarantine (256 MB of freed
#                                    blocks) and its allocator's per-size
#                                    caches grow the process for tens of
#                                    minutes. A single allocation over
#                                    2048 MB still fails the run
#                                    (-malloc_limit_mb).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-30}"
runs="${FUZZ_RUNS:-}"
rss_limit_mb="${FUZZ_RSS_LIMIT_MB:-2048}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(headeye_request_fuzzer
  headeye_script_fuzzer headeye_tables_fuzzer headeye_model_file_fuzzer
  headeye_recordings_fuzzer headeye_capi_fuzzer headeye_rig_file_fuzzer)

if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEADEYE_BUILD_FUZZERS=ON \
    -DHEADEYE_BUILD_TESTS=OFF -DHEADEYE_BUILD_BENCHMARKS=OFF \
    -DHEADEYE_BUILD_CLI=OFF -DHEADEYE_BUILD_CLIENT=OFF \
    -DHEADEYE_BUILD_EXPORT=ON -DHEADEYE_BUILD_PLOT=OFF \
    -DHEADEYE_BUILD_SERVER=OFF -DHEADEYE_BUILD_PYTHON_STUBS=OFF \
    -DHEADEYE_INSTALL=OFF >/dev/null
fi
cmake --build build-fuzz -j2 --target "${targets[@]}"

for target in "${targets[@]}"; do
  name="${target#headeye_}"
  name="${name%_fuzzer}"
  seeds="fuzz/corpus/$name"
  dict=()
  [ ! -f "fuzz/$name.dict" ] || dict=(-dict="fuzz/$name.dict")
  corpus="build-fuzz/corpus/$target"
  artifacts="build-fuzz/artifacts/$target/"
  mkdir -p "$corpus" "$artifacts"
  limit=(-max_total_time="$seconds")
  what="$seconds s"
  if [ -n "$runs" ]; then
    limit=(-runs="$runs")
    what="$runs runs"
  fi
  echo "fuzz: $target ($what; seeds $seeds)"
  start=$(date +%s)
  # The working corpus first (new inputs go there), the seeds read-only.
  status=0
  "build-fuzz/fuzz/$target" "${limit[@]}" "${dict[@]}" -print_final_stats=1 \
    -rss_limit_mb="$rss_limit_mb" -malloc_limit_mb=2048 \
    -artifact_prefix="$artifacts" "$corpus" "$seeds" \
    >"build-fuzz/$target.log" 2>&1 || status=$?
  # The last status line (executions, coverage, corpus), then the totals.
  grep -E "^#[0-9]+" "build-fuzz/$target.log" | tail -n 1 || true
  grep -E "^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb|SUMMARY)|ERROR|Test unit written" \
    "build-fuzz/$target.log" || true
  echo "fuzz: $target exit $status after $(( $(date +%s) - start )) s"
  [ "$status" -eq 0 ] || exit "$status"
done

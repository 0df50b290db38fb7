#!/usr/bin/env bash
# Measures what a headeye-server pod needs, for the requests and limits in
# deploy/k8s/deployment.yaml and the figures in docs/deploy.md: the server's
# resident memory at idle and under load, and streams per second per core
# (from the service bench, which pins the server to one CPU and reports
# streams per server CPU-second).
#
#   deploy/measure-resources.sh [BUILD_DIR]
#
# BUILD_DIR (default build) must hold the bench (bench/service/
# headeye_service_bench) and the CLI. The server measured is the image's own
# binary (copied out of HEADEYE_IMAGE, default localhost/headeye:test, as
# deploy/test-image.sh builds it) when that image exists, else
# BUILD_DIR/server/headeye-server. Loopback only; about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=${1:-build}
image=${HEADEYE_IMAGE:-localhost/headeye:test}
bench=$build_dir/bench/service/headeye_service_bench
cli=$build_dir/client/headeye
[ -x "$bench" ] || { echo "no $bench: build it (cmake --build $build_dir --target headeye_service_bench)" >&2; exit 1; }
[ -x "$cli" ] || { echo "no $cli" >&2; exit 1; }

work=$(mktemp -d /tmp/headeye-measure.XXXXXX)
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

server=$build_dir/server/headeye-server
source_of_server="$server (build tree)"
if command -v buildah >/dev/null && buildah inspect --type image "$image" >/dev/null 2>&1; then
  container=$(buildah from --pull=never "$image")
  mount=$(buildah mount "$container")
  cp "$mount/usr/local/bin/headeye-server" "$work/headeye-server"
  buildah umount "$container" >/dev/null
  buildah rm "$container" >/dev/null
  server=$work/headeye-server
  source_of_server="the image's /usr/local/bin/headeye-server ($image)"
fi

kib() { awk -v key="$1:" '$1 == key { print $2 }' "/proc/$2/status" 2>/dev/null; }

echo "server: $source_of_server"
echo "machine: $(nproc) CPUs, $(awk '/^model name/ { $1 = $2 = $3 = ""; print; exit }' /proc/cpuinfo | sed 's/^ *//')"
echo

# Idle: started, one health call answered, then left alone.
"$server" --listen=127.0.0.1:0 --port_file="$work/port" >"$work/idle.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 100); do [ -s "$work/port" ] && break; sleep 0.1; done
[ -s "$work/port" ] || { echo "the server did not start: $(cat "$work/idle.log")" >&2; exit 1; }
"$cli" health --target="127.0.0.1:$(cat "$work/port")" >/dev/null
sleep 2
idle_rss=$(kib VmRSS "$server_pid")
idle_threads=$(kib Threads "$server_pid")
kill -TERM "$server_pid"
wait "$server_pid" || true
server_pid=""

echo "| load | streams/s | streams per server CPU-s | frames per server CPU-s | server CPU | server RSS peak | errors |"
echo "|---|---|---|---|---|---|---|"
echo "| idle (started, one health call) | - | - | - | - | $((idle_rss / 1024)) MiB ($idle_threads threads) | - |"

# Under load: the bench starts the server as its child; its memory is
# sampled every 50 ms while the bench runs.
run_load() {
  local label=$1
  shift
  "$bench" --targets=service --server_binary="$server" --duration=5s --warmup=1s "$@" >"$work/bench.out" 2>&1 &
  local bench_pid=$! child="" peak=0 rss
  while kill -0 "$bench_pid" 2>/dev/null; do
    if [ -z "$child" ]; then
      child=$(ps -o pid= --ppid "$bench_pid" | head -n1 | tr -d ' ') || true
    fi
    if [ -n "$child" ]; then
      rss=$(kib VmHWM "$child") || true
      if [ -n "$rss" ] && ((rss > peak)); then peak=$rss; fi
    fi
    sleep 0.05
  done
  wait "$bench_pid" || { cat "$work/bench.out" >&2; exit 1; }
  # | service | streams/s | frames/s | first | last | server CPU | streams/CPU-s | frames/CPU-s | client CPU | errors |
  awk -F'|' -v label="$label" -v peak="$((peak / 1024))" '$2 ~ /^ service / {
    printf "| %s | %s | %s | %s | %s | %s MiB | %s |\n", label, $3, $8, $9, $7, peak, $11 }' "$work/bench.out" |
    sed 's/  */ /g'
}

run_load "16 streams, 4 connections, 2 s clip at 60 fps (121 frames)" --streams=16 --channels=4
run_load "64 streams, 16 connections, 2 s clip at 60 fps" --streams=64 --channels=16
run_load "16 streams, 4 connections, 60 s clip at 1000 fps (60001 frames)" --streams=16 --channels=4 --display_time=60 --fps=1000
echo
echo "(server pinned to CPU 1, bench client to CPU 0; RSS peak is the kernel's VmHWM)"

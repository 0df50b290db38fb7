#!/usr/bin/env bash
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# consumer_test.sh BUILD_DIR CONSUMER_SOURCE SERVER_BINARY CMAKE [SANITIZE]
# Installs BUILD_DIR into a fresh prefix, builds the consumer project against
# it and runs it against a headeye-server on a free loopback port. Exits
# non-zero, saying which step failed, if any step does. SANITIZE is the
# build's HEADEYE_SANITIZE ('' for none): libraries built with a sanitizer
# need its runtime in whatever links them, so the consumer is built with
# the same -fsanitize flags, as a user of such a build would.
set -euo pipefail
build_dir=$1 consumer=$2 server_bin=$3 cmake=$4 sanitize=${5:-}
work=$(mktemp -d)
server_pid=
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
step() { echo "consumer_test: $*"; }

step "install into $work/prefix"
"$cmake" --install "$build_dir" --prefix "$work/prefix" >"$work/install.log" ||
  { cat "$work/install.log"; exit 1; }
for f in include/headeye/model/plan.h include/headeye/client/client.h \
         include/headeye/export/frame_writer.h include/headeye/plot/plot.h \
         include/headeye/v1/headeye.grpc.pb.h share/headeye/proto/headeye/v1/headeye.proto \
         lib/cmake/headeye/headeyeConfig.cmake lib/cmake/headeye/headeyeConfigVersion.cmake \
         bin/headeye bin/headeye-server; do
  [ -e "$work/prefix/$f" ] || { echo "consumer_test: not installed: $f"; exit 1; }
done
# Nothing of the source or build tree may leak into the installed package.
if grep -rqE "$(dirname "$consumer")|$build_dir" "$work/prefix/lib/cmake/headeye"; then
  echo "consumer_test: the installed CMake files point into the build or source tree:"
  grep -rnE "$(dirname "$consumer")|$build_dir" "$work/prefix/lib/cmake/headeye" | head
  exit 1
fi

step "configure and build the consumer with find_package(headeye)"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
"$cmake" -S "$consumer" -B "$work/consumer-build" "${generator[@]}" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  ${sanitize:+-DCMAKE_CXX_FLAGS=-fsanitize=$sanitize} \
  ${sanitize:+-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=$sanitize} >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/consumer-build" -j2 >"$work/build.log" 2>&1 ||
  { cat "$work/build.log"; exit 1; }

step "start headeye-server on a free loopback port"
"$work/prefix/bin/headeye-server" --listen=127.0.0.1:0 --port-file="$work/port" \
  --log-level=warn &
server_pid=$!
for _ in $(seq 200); do [ -s "$work/port" ] && break; sleep 0.05; done
[ -s "$work/port" ] || { echo "consumer_test: the server did not start"; exit 1; }
target="127.0.0.1:$(cat "$work/port")"

step "run the consumer against $target"
"$work/consumer-build/headeye_consumer" "$target" >"$work/out.csv"
lines=$(wc -l <"$work/out.csv")
# 55 deg / 2.0 s at 60 fps has N = 121 frames, plus the header.
[ "$lines" -eq 122 ] || { echo "consumer_test: expected 122 CSV lines, got $lines"; exit 1; }
head -1 "$work/out.csv" | grep -q '^index,time_s,head_yaw_deg' ||
  { echo "consumer_test: no CSV header"; exit 1; }
step "ok"

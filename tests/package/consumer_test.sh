#!/usr/bin/env bash
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# consumer_test.sh BUILD_DIR CONSUMERS_DIR SERVER_BINARY CMAKE [SANITIZE]
# Installs BUILD_DIR into a fresh prefix, then builds against it, with
# find_package(headeye) alone:
#   CONSUMERS_DIR/behaviour_consumer  the behaviour component (and model) only
#   CONSUMERS_DIR/model_consumer  the model component only, with Protobuf,
#                                 gRPC and OpenSSL made unfindable; it runs
#                                 a Clip in-process;
#   CONSUMERS_DIR/c_consumer      the C API (component c) from C99;
#   CONSUMERS_DIR/consumer        every library; it runs against a
#                                 headeye-server on a free loopback port;
# and checks that an unknown component fails find_package, naming it, that
# the installed plan evaluator compiles on its own, that generate_stubs.sh
# run from the prefix makes the installed Python stubs, and that the
# installed Python client's CSV equals the installed CLI's. Exits
# non-zero, saying which step failed, if any step does. SANITIZE is the
# build's HEADEYE_SANITIZE ('' for none): libraries built with a sanitizer
# need its runtime in whatever links them, so the consumer is built with
# the same -fsanitize flags, as a user of such a build would.
set -euo pipefail
build_dir=$1 consumers=$2 server_bin=$3 cmake=$4 sanitize=${5:-}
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
for f in include/headeye/model/clip.h include/headeye/client/client.h \
         include/headeye/proto/model_file.h include/headeye/v1/model_file.pb.h \
         include/headeye/export/frame_writer.h include/headeye/plot/plot.h \
         include/headeye/v1/headeye.grpc.pb.h share/headeye/proto/headeye/v1/headeye.proto \
         lib/cmake/headeye/headeyeConfig.cmake lib/cmake/headeye/headeyeConfigVersion.cmake \
         lib/cmake/headeye/headeye-model-targets.cmake \
         share/headeye/engine/plan_evaluator.h share/headeye/engine/plan_evaluator.cc \
         share/headeye/python/headeye_client.py share/headeye/python/generate_stubs.sh \
         share/headeye/python/headeye/v1/headeye_pb2.py \
         share/headeye/python/headeye/v1/headeye_pb2_grpc.py \
         include/headeye/c/headeye.h share/headeye/csharp/Headeye.cs \
         share/headeye/view/index.html share/headeye/view/viewer.js \
         share/headeye/view/three.module.js share/headeye/view/three.core.js \
         bin/headeye bin/headeye-server; do
  [ -e "$work/prefix/$f" ] || { echo "consumer_test: not installed: $f"; exit 1; }
done
step "the installed headeye view finds its page in share/headeye/view"
"$work/prefix/bin/headeye" view --local --listen 127.0.0.1:0 2>"$work/view.err" &
view=$!
for _ in $(seq 200); do
  grep -q "serving http" "$work/view.err" && break
  kill -0 "$view" 2>/dev/null || break
  sleep 0.05
done
kill -INT "$view" 2>/dev/null
wait "$view" || true
grep -q "serving http" "$work/view.err" ||
  { echo "consumer_test: the installed headeye view did not start:"; cat "$work/view.err"; exit 1; }
# Nothing of the source or build tree may leak into the installed package.
source_tree=$(cd "$consumers/../.." && pwd)
if grep -rqE "$source_tree|$build_dir" "$work/prefix/lib/cmake/headeye"; then
  echo "consumer_test: the installed CMake files point into the build or source tree:"
  grep -rnE "$source_tree|$build_dir" "$work/prefix/lib/cmake/headeye" | head
  exit 1
fi
# Headers are found from <prefix>/include as "headeye/...", never from a
# directory inside it, where their names could clash with a user's.
if grep -rqE '/include/headeye' "$work/prefix/lib/cmake/headeye"; then
  echo "consumer_test: a target puts a directory under include/ on the include path:"
  grep -rnE '/include/headeye' "$work/prefix/lib/cmake/headeye" | head
  exit 1
fi

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
# build NAME [CMAKE ARGS...]: configures and builds CONSUMERS_DIR/NAME.
build() {
  local name=$1
  shift
  "$cmake" -S "$consumers/$name" -B "$work/$name-build" "${generator[@]}" \
    -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
    ${sanitize:+-DCMAKE_CXX_FLAGS=-fsanitize=$sanitize} \
    ${sanitize:+-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=$sanitize} \
    "$@" >"$work/$name-configure.log" 2>&1 ||
    { cat "$work/$name-configure.log"; exit 1; }
  "$cmake" --build "$work/$name-build" -j2 >"$work/$name-build.log" 2>&1 ||
    { cat "$work/$name-build.log"; exit 1; }
}

step "the model alone: find_package(headeye COMPONENTS model) without Protobuf, gRPC, OpenSSL"
build model_consumer -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_gRPC=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenSSL=ON
if ldd "$work/model_consumer-build/headeye_model_consumer" | grep -qE 'libgrpc|libprotobuf|libcrypto'; then
  echo "consumer_test: the model-only consumer links the RPC stack:"
  ldd "$work/model_consumer-build/headeye_model_consumer" | grep -E 'libgrpc|libprotobuf|libcrypto'
  exit 1
fi
out=$("$work/model_consumer-build/headeye_model_consumer")
[ "$out" = "frames 121 gaze_end 54.12" ] ||
  { echo "consumer_test: the model-only consumer printed '$out'"; exit 1; }

step "behaviours alone: find_package(headeye COMPONENTS behaviour) without Protobuf, gRPC"
build behaviour_consumer -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_gRPC=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenSSL=ON
out=$("$work/behaviour_consumer-build/headeye_behaviour_consumer")
case "$out" in
  "targets "*" frames 301") ;;
  *) echo "consumer_test: the behaviour consumer printed '$out'"; exit 1 ;;
esac

step "the C API alone: find_package(headeye COMPONENTS c) in a C project"
build c_consumer
out=$("$work/c_consumer-build/headeye_c_consumer")
[ "$out" = "frames 121 gaze_end 54.12" ] ||
  { echo "consumer_test: the C consumer printed '$out'"; exit 1; }

step "an unknown component fails find_package, naming it"
mkdir -p "$work/unknown"
cat >"$work/unknown/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(headeye_unknown_component LANGUAGES CXX)
find_package(headeye REQUIRED COMPONENTS model no_such_component)
CMAKE
if "$cmake" -S "$work/unknown" -B "$work/unknown-build" \
    -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/unknown.log" 2>&1; then
  echo "consumer_test: find_package accepted an unknown component"; exit 1
fi
grep -q "no component no_such_component" "$work/unknown.log" ||
  { cat "$work/unknown.log"; echo "consumer_test: the error does not name the component"; exit 1; }

step "the installed plan evaluator compiles on its own (plain C++17)"
"${CXX:-c++}" -std=c++17 -Wall -Wextra -Werror -c \
  "$work/prefix/share/headeye/engine/plan_evaluator.cc" -o "$work/plan_evaluator.o" ||
  { echo "consumer_test: the installed plan evaluator does not compile"; exit 1; }

step "generate_stubs.sh from the installed prefix makes the installed stubs"
bash "$work/prefix/share/headeye/python/generate_stubs.sh" "$work/stubs" >/dev/null
for f in headeye_pb2.py headeye_pb2_grpc.py; do
  cmp -s "$work/stubs/headeye/v1/$f" "$work/prefix/share/headeye/python/headeye/v1/$f" ||
    { echo "consumer_test: generate_stubs.sh made a different $f"; exit 1; }
done

step "every library: configure and build the consumer with find_package(headeye)"
build consumer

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

step "the installed Python client, with its installed stubs, against $target"
/usr/bin/python3 "$work/prefix/share/headeye/python/headeye_client.py" --target "$target" \
  --angle 55 --display-time 2.0 --fps 60 --mode paper >"$work/python.csv"
"$work/prefix/bin/headeye" synth --target "$target" \
  --angle 55 --display-time 2.0 --fps 60 --mode paper >"$work/cli.csv"
cmp -s "$work/python.csv" "$work/cli.csv" ||
  { echo "consumer_test: the installed Python client's CSV differs from the CLI's"; exit 1; }
step "ok"

#!/usr/bin/env bash
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# generate_stubs.sh [OUT_DIR]: generates the Python messages and gRPC stubs
# headeye_client.py imports (OUT_DIR/headeye/v1/headeye_pb2.py and
# headeye_pb2_grpc.py) from headeye/v1/headeye.proto with protoc and
# grpc_python_plugin (Debian: protobuf-compiler, protobuf-compiler-grpc).
# OUT_DIR defaults to this script's directory, where headeye_client.py looks
# first; elsewhere, point HEADEYE_PYTHON_STUBS at it.
#
# The .proto is found in $HEADEYE_PROTO_DIR if set, else beside an installed
# copy (PREFIX/share/headeye/proto, when this script runs from
# PREFIX/share/headeye/python), else in the source tree (proto/, when it
# runs from examples/python). In the source tree the stubs are ignored by
# git; the CMake build generates the same into BUILD/proto/python.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here}
proto_dir=${HEADEYE_PROTO_DIR:-}
if [ -z "$proto_dir" ]; then
  for candidate in "$here/../proto" "$here/../../proto"; do
    if [ -f "$candidate/headeye/v1/headeye.proto" ]; then
      proto_dir=$(cd "$candidate" && pwd)
      break
    fi
  done
fi
if [ -z "$proto_dir" ] || [ ! -f "$proto_dir/headeye/v1/headeye.proto" ]; then
  echo "generate_stubs: headeye/v1/headeye.proto not found (set HEADEYE_PROTO_DIR)" >&2
  exit 2
fi
plugin=$(command -v grpc_python_plugin) ||
  { echo "generate_stubs: grpc_python_plugin not found (protobuf-compiler-grpc)" >&2; exit 2; }
mkdir -p "$out"
protoc -I "$proto_dir" --python_out="$out" --grpc_python_out="$out" \
  --plugin=protoc-gen-grpc_python="$plugin" headeye/v1/headeye.proto
echo "generated $out/headeye/v1/headeye_pb2.py and headeye_pb2_grpc.py from $proto_dir"

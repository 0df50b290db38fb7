#!/usr/bin/env bash
# Generates the Python messages and gRPC stubs for headeye_client.py from the
# project's proto into this directory (headeye/v1/headeye_pb2*.py, ignored by
# git). The CMake build does the same into BUILD/proto/python.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
protoc -I "$root/proto" --python_out="$here" --grpc_python_out="$here" \
  --plugin=protoc-gen-grpc_python="$(command -v grpc_python_plugin)" \
  headeye/v1/headeye.proto
echo "generated $here/headeye/v1/headeye_pb2.py and headeye_pb2_grpc.py"

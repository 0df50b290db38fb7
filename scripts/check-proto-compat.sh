#!/usr/bin/env bash
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# check-proto-compat.sh: fails when proto/headeye/v1/*.proto breaks the v1
# wire contract. The contract is proto/compat/headeye-v1.json, a buf image
# (the compiled descriptors, JSON, no source info) of the v1 protos as
# released; `buf breaking` compares every message, field (number, type,
# name, label, JSON name), enum value, service and RPC of the tree's protos
# with it, under the rules proto/buf.yaml names (FILE: wire, JSON and
# generated-code compatibility). Adding fields, values, messages or RPCs
# passes; renumbering, retyping, renaming or removing anything fails.
#
# buf is the npm package @bufbuild/buf pinned in tools/package.json
# (scripts/setup.sh runs npm ci); with the baseline in the tree it needs no
# network. Before the real check the script proves the check can fail: a
# copy of the protos with one field renumbered must be refused.
#
#   scripts/check-proto-compat.sh            the check
#   scripts/check-proto-compat.sh --update   rewrite the baseline from the
#                                            tree (only when a new major
#                                            version of the contract is cut)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
buf=${BUF:-$PWD/tools/node_modules/.bin/buf}
baseline=compat/headeye-v1.json
[ -x "$buf" ] || { echo "check-proto-compat: $buf not found (scripts/setup.sh installs it)" >&2; exit 2; }

if [ "${1:-}" = --update ]; then
  (cd proto && "$buf" build --exclude-source-info --path headeye -o -#format=json) |
    python3 -c 'import json, sys; json.dump(json.load(sys.stdin), sys.stdout, indent=1, sort_keys=True); print()' \
      >"proto/$baseline"
  echo "check-proto-compat: wrote proto/$baseline"
  exit 0
fi
[ -s "proto/$baseline" ] || { echo "check-proto-compat: no baseline proto/$baseline" >&2; exit 2; }

# The check must be able to fail: renumber GazeRequest's first field in a
# copy and expect buf to refuse it.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r proto/buf.yaml proto/headeye proto/grpc "$work/"
sed -i -E '/^message GazeRequest \{/,/^\}/{0,/= 1;/s/= 1;/= 99;/}' "$work/headeye/v1/headeye.proto"
if cmp -s proto/headeye/v1/headeye.proto "$work/headeye/v1/headeye.proto"; then
  echo "check-proto-compat: could not make the renumbered copy for the self-check" >&2
  exit 2
fi
if (cd "$work" && "$buf" breaking --against "$root/proto/$baseline" >"$work/self.log" 2>&1); then
  echo "check-proto-compat: buf accepted a renumbered field; the check cannot fail:" >&2
  cat "$work/self.log" >&2
  exit 2
fi

if ! (cd proto && "$buf" breaking --against "$baseline"); then
  echo "check-proto-compat: proto/headeye/v1 breaks the v1 contract (proto/$baseline)" >&2
  exit 1
fi
echo "check-proto-compat: proto/headeye/v1 keeps the v1 contract (proto/$baseline)"

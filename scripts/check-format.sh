#!/usr/bin/env bash
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# check-format.sh [FILE...]: fails, naming each file, when any of the tree's
# C++ (*.cc, *.h) differs from what clang-format makes of it with the
# repository's .clang-format (Google style). With no FILE it checks every
# tracked C++ file (git ls-files), or, outside a git checkout, every one
# under the tree but build directories and node_modules. Fix a file with
# `clang-format -i FILE`.
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
command -v "$clang_format" >/dev/null ||
  { echo "check-format: $clang_format not found (scripts/setup.sh installs it)" >&2; exit 2; }

files=()
if (($#)); then
  files=("$@")
elif git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cc' '*.h')
else
  mapfile -t files < <(find . \( -name 'build*' -o -name node_modules -o -name .git \) -prune \
    -o -type f \( -name '*.cc' -o -name '*.h' \) -print | sed 's|^\./||' | sort)
fi
((${#files[@]})) || { echo "check-format: no C++ files found" >&2; exit 2; }

# One clang-format run over every file; it names each line it would change
# as FILE:LINE:COL: error: ..., so the failing files are read off that.
report=$("$clang_format" --style=file --dry-run -Werror "${files[@]}" 2>&1) && rc=0 || rc=$?
if ((rc)); then
  mapfile -t failing < <(sed -nE 's/^(.+):[0-9]+:[0-9]+: error: .*/\1/p' <<<"$report" | sort -u)
  if ((${#failing[@]} == 0)); then
    echo "check-format: clang-format failed (exit $rc):" >&2
    echo "$report" >&2
    exit "$rc"
  fi
  echo "check-format: ${#failing[@]} of ${#files[@]} files are not clang-formatted" \
    "(clang-format -i FILE fixes one):" >&2
  printf '  %s\n' "${failing[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"

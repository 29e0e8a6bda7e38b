#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fails when a tracked C++ file differs from the repository's .clang-format (run by run_tests.sh,
# so CI refuses unformatted code). Fix with: git ls-files '*.cc' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format > /dev/null || { echo "[format] clang-format not found (bringup/install.sh installs it)"; exit 1; }
mapfile -t files < <(git ls-files '*.cc' '*.h' 2> /dev/null || find . -path ./build -prune -o \( -name '*.cc' -o -name '*.h' \) -print)
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
if ! clang-format --dry-run -Werror "${files[@]}" 2> "$log"; then
  grep -m 20 'error:' "$log" || true
  echo "[format] $(grep -c 'error:' "$log") places differ from .clang-format; fix with: git ls-files '*.cc' '*.h' | xargs clang-format -i"
  exit 1
fi
echo "[format] ${#files[@]} files match .clang-format"

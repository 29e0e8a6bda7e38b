#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan) into build-fuzz/ and runs each on
# a copy of its committed seed corpus (fuzz/corpus/<reader>/), one line of figures per harness:
# executions, coverage (edges), corpus size, findings. Exit 1 when any harness finds an input that
# crashes, leaks, hangs or trips a sanitizer; the input is kept in build-fuzz/findings/<reader>/.
#   fuzz/run_fuzzers.sh [--seconds S | --runs N] [READER...]     (default: --seconds 3, every reader)
# CI runs the default; the bench figures in docs/fuzzing.md come from longer runs.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time=3)
readers=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    -h|--help) sed -n '3,9p' "$0"; exit 0 ;;
    *) readers+=("$1"); shift ;;
  esac
done
[ ${#readers[@]} -gt 0 ] || readers=($(ls fuzz/corpus))

if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DNBV_FUZZ=ON -DCMAKE_BUILD_TYPE=Release \
    > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
fi
cmake --build build-fuzz -j"${NBV_BUILD_JOBS:-2}" --target nbv_fuzzers >> build-fuzz.log 2>&1 \
  || { tail -n 40 build-fuzz.log; exit 1; }

failed=0
for reader in "${readers[@]}"; do
  binary="build-fuzz/bin/nbv_fuzz_${reader}"
  [ -x "$binary" ] || { echo "[fuzz] no harness for '${reader}'"; exit 1; }
  work=$(mktemp -d)
  findings="build-fuzz/findings/${reader}"
  mkdir -p "$findings"
  cp -r "fuzz/corpus/${reader}/." "$work/"
  set +e
  "$binary" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="${findings}/" "$work" > "$work.log" 2>&1
  code=$?
  set -e
  done_line=$(grep -E "^#[0-9]+[[:space:]]+DONE" "$work.log" | tail -n 1 || true)
  runs=$(grep -oE "stat::number_of_executed_units: *[0-9]+" "$work.log" | grep -oE "[0-9]+$" || echo 0)
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<< "$done_line")
  corpus=$(sed -nE 's/.* corp: ([0-9]+\/[0-9]+[a-zA-Z]*).*/\1/p' <<< "$done_line")
  # A "slow unit" (an input that took more than 10 s of wall time) is what a loaded machine makes
  # of an ordinary input, not a finding: a real hang is a timeout (-timeout) and fails the run.
  rm -f "$findings"/slow-unit-*
  found=$(ls "$findings" | wc -l)
  printf '[fuzz] %-18s %10s executions, coverage %5s edges, corpus %-12s findings %s\n' \
    "$reader" "$runs" "${cov:-?}" "${corpus:-?}" "$found"
  if [ "$code" -ne 0 ] || [ "$found" -ne 0 ]; then
    failed=1
    { grep -E "ERROR|what\(\)|SUMMARY" "$work.log" || tail -n 3 "$work.log"; } | head -n 5 \
      | sed 's/^/[fuzz]   /'
  fi
  rm -rf "$work" "$work.log"
done
exit "$failed"

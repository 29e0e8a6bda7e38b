#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's test command: install what is needed (with the tests' own packages), build, check formatting (.clang-format), run
# every Catch2 case through CTest, then every fuzz harness for a few seconds on its seed corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
bash bringup/install.sh --tests
bash bringup/check_format.sh
(cd build && ctest --output-on-failure --no-tests=error -j2 "$@")
bash fuzz/run_fuzzers.sh --seconds 3

#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's test command: install what is needed (with the tests' own packages), build, check formatting (.clang-format), run
# every Catch2 case through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash bringup/install.sh --tests
bash bringup/check_format.sh
cd build
ctest --output-on-failure --no-tests=error -j2 "$@"

#!/usr/bin/env bash
# The whole test suite, from a clean clone: packages, configure (warnings as errors), build, ctest.
# Long statistical validation runs are excluded here; run them with: ctest --test-dir build -L validation
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${EDWARDS_BUILD_DIR:-$root/build}
"$root/scripts/build.sh" "$build" -DEDWARDS_WERROR=ON
ctest --test-dir "$build" -LE validation --output-on-failure -j "$(nproc)" "$@"

#!/usr/bin/env bash
# The main job, from a clean clone: packages, configure, build, then `edwards reproduce --quick`
# (packing, frictionless and frictional shear with the Einstein-relation temperature, Edwards
# annealing, figures and a report) into ./out/. Extra arguments go to `edwards reproduce`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${EDWARDS_BUILD_DIR:-$root/build}
"$root/scripts/build.sh" "$build"
mkdir -p "$root/out"
cd "$root/out"
EDWARDS_ROOT="$root" exec "$build/bin/edwards" reproduce --quick "$@"

#!/usr/bin/env bash
# Builds edwards_bench (Release, -O3) and times edwards against LAMMPS (lmp, one core) on the same
# packings: 200 grains and 10,648 grains, best of 3 interleaved repeats. Results: table on stdout,
# and $build/bench-results.md, $build/bench-results.csv. Packings are prepared once and cached
# in $build/bench-cache (the 10,648-grain one takes a while the first time).
# Usage: bench/run.sh [edwards_bench options, e.g. --sizes 200 --steps 20000]
# Build dir: $EDWARDS_BUILD_DIR, default build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${EDWARDS_BUILD_DIR:-$root/build}
gen=()
command -v ninja >/dev/null && [ ! -f "$build/Makefile" ] && gen=(-G Ninja)
cmake -S "$root" -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j 2 --target edwards_bench
export OMP_NUM_THREADS=1
"$build/bin/edwards_bench" --cache "$build/bench-cache" --out "$build/bench-results" "$@"

#!/usr/bin/env bash
# Builds edwards_bench (Release, -O3) and, in one run: times edwards against LAMMPS (lmp, one core)
# on the same packings (200 and 10,648 grains, best of 3 interleaved repeats), edwards on 1 and 2
# threads (and two independent 200-grain runs side by side), a per-phase profile, and the cost per
# atom-step from 1,331 to 970,299 grains with the memory per grain. Results: tables on stdout, and
# $build/bench-results.md, $build/bench-results.csv. Packings are prepared once and cached in
# $build/bench-cache (the 1,331-grain one takes a few minutes the first time).
# Usage: bench/run.sh [--quick] [edwards_bench options, e.g. --sizes 200 --steps 20000]
#   --quick: fewer steps, one repeat, the scan to 85,184 grains only (under 2 minutes once cached).
# Build dir: $EDWARDS_BUILD_DIR, default build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${EDWARDS_BUILD_DIR:-$root/build}
args=()
if [ "${1:-}" = "--quick" ]; then
  shift
  args=(--sizes 200 10648 --steps 5000 200 --repeats 1 --scaling 1331 10648 85184 --scaling-atom-steps 4e6)
fi
gen=()
command -v ninja >/dev/null && [ ! -f "$build/Makefile" ] && gen=(-G Ninja)
cmake -S "$root" -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j 2 --target edwards_bench
export OMP_NUM_THREADS=1
echo "bench: load average before the run: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
"$build/bin/edwards_bench" --cache "$build/bench-cache" --out "$build/bench-results" "${args[@]}" "$@"
echo "bench: load average after the run: $(cut -d' ' -f1-3 /proc/loadavg)" >&2

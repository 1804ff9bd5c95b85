#!/usr/bin/env bash
# Writes one file of each kind `edwards` writes (pack, shear, fdt, anneal, population: tiny runs of 64
# grains, a few seconds in all), then check_mdanalysis.py opens each with MDAnalysis. Exit 77
# (ctest's SKIP_RETURN_CODE) when Debian's python3 has no MDAnalysis.
# Usage: run_readers.sh EDWARDS_BINARY WORK_DIR SOURCE_DIR
set -euo pipefail
bin=$1 work=$2 root=$3
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
if ! "$py" -c "import MDAnalysis, h5py, numpy" 2>/dev/null; then
  echo "SKIPPED: $py has no MDAnalysis (Debian's python3-mdanalysis, installed by scripts/setup.sh)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
cd "$work"
run() {  # run NAME ARGS...: the log is shown only when the run fails
  local name=$1
  shift
  "$bin" "$@" > "$name.log" 2>&1 || { cat "$name.log"; echo "run_readers: edwards $* failed" >&2; exit 1; }
}
run pack pack --grains 64 --seed 3 -o pack.h5
# A fast shear (rate 5e-2, strain 0.62 at the end) so that the offset passes L/2: the tilt of the
# last frames is negative (D - L), the range LAMMPS and the H5MD edges use.
run shear shear -i pack.h5 -o shear.h5 --steps 80 --rate 5e-2 --frame-every 20 --progress-seconds 0
# More frames (one per origin, and the first) than lags: every frame must read although the lag
# series and fits have fewer rows (they are under /results/series, not /observables).
run fdt fdt -i pack.h5 -o fdt.h5 --rate 1e-2 --origins 10 --lags 8 --window-strain 1e-4 --transient-strain 0 \
  --no-figures --progress-seconds 0
run anneal anneal -i shear.h5 -o anneal.h5 --t-dyn 1e-5 --equilibrate-steps 20 --anneal-steps 20 --path-steps 20 \
  --quench-steps 20 --no-figures --progress-seconds 0
# Population annealing of the auxiliary model from the sheared state (4 replicas, stages / 100;
# the shear file is its own reference with T_dyn given).
run population population -i shear.h5 -o population.h5 --t-dyn 1e-5 --replicas 4 --scale 0.01 --no-paper-paths \
  --start shear --curve-points 2 --progress-seconds 0
"$py" -W ignore "$here/check_mdanalysis.py" pack.h5 shear.h5 fdt.h5 anneal.h5 population.h5

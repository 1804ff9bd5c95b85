#!/usr/bin/env bash
# The throughput of `edwards fdt` through each engine, side by side in two rounds (docs/lammps.md,
# "edwards fdt --backend lammps"): native with 1 and 2 threads, the LAMMPS backend on 1 and 2 MPI
# ranks, on the oracle's 200-grain packing and on it tiled 3 x 3 x 3 (5400 grains). Not a test:
# run it by hand from the source tree, `tests/lammps_backend/fdt_backends.sh [build/bin/edwards]`.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
edwards=${1:-$root/build/bin/edwards}
out=$(mktemp -d "${TMPDIR:-/tmp}/fdt_backends.XXXXXX")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
python3 "$root/bench/replicate_data.py" "$root/tests/oracle/data/packing-200.data" 3 "$out/p5400.data" >/dev/null
common="--rate 1e-3 --dt 0.02 -f 2e-4 --twin --no-figures --progress-seconds 0"
small="-i $root/tests/oracle/data/packing-200.data --transient-strain 0.02 --origins 4 --window-strain 0.1 --lags 20"
large="-i $out/p5400.data --transient-strain 0.01 --origins 2 --window-strain 0.02 --lags 8"
for round in 1 2; do
  for size in small large; do
    args="${!size} $common"
    nice -n 10 "$edwards" --threads 1 fdt $args -o "$out/$size-n1.h5" >/dev/null 2>&1
    nice -n 10 "$edwards" --threads 2 fdt $args -o "$out/$size-n2.h5" >/dev/null 2>&1
    nice -n 10 mpirun -np 1 "$edwards" --threads 1 fdt $args --backend lammps -o "$out/$size-l1.h5" >/dev/null 2>&1
    nice -n 10 mpirun -np 2 "$edwards" fdt $args --backend lammps -o "$out/$size-l2.h5" >/dev/null 2>&1
    for k in n1 n2 l1 l2; do
      python3 -c "
import json; d = json.load(open('$out/$size-$k.summary.json'))
print('round $round $size $k: steps', d['steps'], 'seconds %.2f' % d['seconds'], 'steps/s %.0f' % (d['steps'] / d['seconds']),
      'T_dyn(type1) %.6e' % d['t_dyn']['type1']['value'], 'P %.8e' % d['pressure_during_shear']['value'])"
    done
    uptime
  done
done
rm -rf "$out"

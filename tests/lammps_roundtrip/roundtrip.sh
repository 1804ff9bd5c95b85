#!/usr/bin/env bash
# LAMMPS both ways (docs/lammps.md): `edwards pack --lammps` writes a packing as a LAMMPS data
# file; Debian's `lmp` reads it, shears it for a few steps with the decks' contact law and writes
# its state with write_data; `edwards shear` reads that file back and shears it further. Then
# check_roundtrip.py compares what each side read with what the other wrote. Exit 77 (ctest's
# SKIP_RETURN_CODE) when no lmp is installed.
# Usage: roundtrip.sh EDWARDS_BINARY WORK_DIR SOURCE_DIR
set -euo pipefail
bin=$1 work=$2 root=$3
here=$(cd "$(dirname "$0")" && pwd)
lmp=$(command -v lmp || command -v lmp_serial || true)
if [ -z "$lmp" ]; then
  echo "SKIPPED: no lmp or lmp_serial on PATH (Debian's lammps package, installed by scripts/setup.sh)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
cd "$work"
"$bin" pack --grains 64 --seed 5 -o pack.h5 --lammps pack.data > pack.log 2>&1 ||
  { cat pack.log; echo "roundtrip: edwards pack failed" >&2; exit 1; }
# 40 steps at rate 1e-2: the tilt grows by 40 x 0.02 x 1e-2 L = 8e-3 L, enough to see the offset.
"$lmp" -log lmp.log -screen none -in "$here/roundtrip.in" -var data pack.data -var out lammps.data \
  -var rate 1e-2 -var nsteps 40 ||
  { tail -20 lmp.log; echo "roundtrip: lmp failed on edwards' data file" >&2; exit 1; }
"$bin" shear -i lammps.data -o shear.h5 --steps 20 --rate 1e-2 --keep-velocities --progress-seconds 0 \
  > shear.log 2>&1 || { cat shear.log; echo "roundtrip: edwards shear failed on LAMMPS' write_data file" >&2; exit 1; }
"$root/scripts/python.sh" "$here/check_roundtrip.py" "$work"

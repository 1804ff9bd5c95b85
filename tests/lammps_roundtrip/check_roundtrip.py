"""Checks of tests/lammps_roundtrip (roundtrip.sh ran the three programs in WORK_DIR).

1. edwards -> LAMMPS: lmp read every atom of pack.data, and pack.data holds pack.h5's grains.
2. LAMMPS -> edwards: the first frame of shear.h5 is the state LAMMPS wrote (lammps.data): same
   ids, the positions the same points of the sheared lattice, the velocities exactly (shear ran
   with --keep-velocities), the yz tilt as the Lees-Edwards offset (strain = offset / L).
3. LAMMPS did shear: the tilt is the one fix deform gives after its steps.
Usage: check_roundtrip.py WORK_DIR
"""
import re
import sys

import h5py
import numpy as np


def read_data(path):
    """Box length, yz tilt, and per-id positions and velocities of an atom_style sphere file."""
    lines = open(path).read().splitlines()
    lo_hi, yz = {}, 0.0
    atoms, vel, section = {}, {}, None
    for raw in lines[1:]:
        line = raw.split("#")[0].split()
        if not line:
            continue
        if line[-2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            lo_hi[line[-2][0]] = (float(line[0]), float(line[1]))
        elif line[-3:] == ["xy", "xz", "yz"]:
            yz = float(line[2])
        elif not re.match(r"^[-+0-9.]", line[0]):
            section = " ".join(line)
        elif section == "Atoms":
            atoms[int(line[0])] = np.array([float(v) for v in line[4:7]])
        elif section == "Velocities":
            vel[int(line[0])] = np.array([float(v) for v in line[1:4]])
    lengths = {k: hi - lo for k, (lo, hi) in lo_hi.items()}
    assert abs(lengths["x"] - lengths["y"]) < 1e-12 * lengths["x"], lengths
    lo = np.array([lo_hi[k][0] for k in "xyz"])
    return lengths["x"], yz, {i: x - lo for i, x in atoms.items()}, vel


def same_lattice_point(a, b, L, yz):
    """Largest distance between a and b after removing whole periods of the sheared lattice."""
    d = a - b
    nz = np.round(d[:, 2] / L)
    d[:, 2] -= nz * L
    d[:, 1] -= nz * yz
    d[:, 1] -= np.round(d[:, 1] / L) * L
    d[:, 0] -= np.round(d[:, 0] / L) * L
    return np.abs(d).max()


def main(work):
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    L0, yz0, packed, _ = read_data(f"{work}/pack.data")
    with h5py.File(f"{work}/pack.h5", "r") as f:
        ids = f["particles/all/id"][()]
        x = f["particles/all/position/value"][-1]
    check(sorted(packed) == sorted(ids.tolist()), f"pack.data has the {len(ids)} grains of pack.h5")
    check(max(np.abs(packed[i] - x[k]).max() for k, i in enumerate(ids)) == 0.0,
          "pack.data positions are pack.h5's, digit for digit")
    log = open(f"{work}/lmp.log").read()
    check(re.search(rf"\b{len(ids)} atoms\b", log) is not None, f"lmp read {len(ids)} atoms from pack.data")

    L, yz, atoms, vel = read_data(f"{work}/lammps.data")
    steps = int(re.search(r"Loop time of \S+ on \d+ procs for (\d+) steps", log).group(1))
    expected_tilt = yz0 + steps * 0.02 * 1e-2 * L
    check(abs(L - L0) < 1e-12 * L0, "LAMMPS kept the box length")
    check(steps == 40 and abs(yz - expected_tilt) < 1e-9 * L,
          f"LAMMPS sheared: {steps} steps, tilt yz = {yz:.6g} (fix deform: {expected_tilt:.6g})")
    check(sorted(atoms) == sorted(ids.tolist()), "lammps.data has the same atom ids")

    with h5py.File(f"{work}/shear.h5", "r") as f:
        p = f["particles/all"]
        sid = p["id"][()]
        xs = p["position/value"][0]
        vs = p["velocity/value"][0]
        le = p["box/lees_edwards/value"][0]
    xl = np.array([atoms[i] for i in sid])
    vl = np.array([vel[i] for i in sid])
    offset = yz % L
    check(abs(le[0] - L) < 1e-12 * L, "edwards read the box length")
    check(abs(le[1] - offset) < 1e-12 * L and abs(le[2] - offset / L) < 1e-12,
          f"edwards read the tilt as the Lees-Edwards offset {le[1]:.6g} (strain {le[2]:.6g})")
    dist = same_lattice_point(xs, xl, L, yz)
    check(dist < 1e-12 * L, f"edwards' first frame is LAMMPS' positions (largest difference {dist:.2e})")
    check(np.abs(vs - vl).max() == 0.0, "edwards' first frame has LAMMPS' velocities exactly")
    moved = same_lattice_point(np.array([packed[i] for i in sid]), xl, L, yz)
    check(moved > 0.0, f"LAMMPS moved the grains (largest displacement {moved:.2e})")
    if failures:
        sys.exit(f"check_roundtrip: {len(failures)} checks failed")


if __name__ == "__main__":
    main(sys.argv[1])

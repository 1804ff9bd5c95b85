#!/usr/bin/env python3
"""Replicates an unsheared LAMMPS data file (atom_style sphere, as edwards writes it) c x c x c
times: a periodic packing tiled by its own period is the same packing, c^3 times larger. Used for
the large-N demonstration of the LAMMPS backend (docs/lammps.md).

    bench/replicate_data.py tests/oracle/data/packing-200.data 8 big.data   # 102,400 grains
"""
import sys


def main(src, c, dst):
    c = int(c)
    lines = open(src).read().split("\n")
    length, atoms, types = None, [], None
    section = None
    for line in lines:
        words = line.split()
        if len(words) == 4 and words[2:] == ["xlo", "xhi"]:
            lo, hi = float(words[0]), float(words[1])
            length = hi - lo
        elif len(words) == 6 and words[3:] == ["xy", "xz", "yz"]:
            if any(float(w) != 0.0 for w in words[:3]):
                sys.exit("replicate_data: the box is tilted (a sheared packing); accepted: tilt 0")
        elif len(words) == 3 and words[1:] == ["atom", "types"]:
            types = int(words[0])
        elif words[:1] in (["Atoms"], ["Velocities"]):
            section = words[0]
        elif section == "Atoms" and len(words) == 10:
            atoms.append(words)
    if length is None or not atoms:
        sys.exit(f"replicate_data: {src} has no box or no Atoms section")
    n = len(atoms)
    out = [f"{n * c ** 3} grains: {src} replicated {c}^3", "", f"{n * c ** 3} atoms", f"{types} atom types", ""]
    for axis in ("x", "y", "z"):
        out.append(f"0 {length * c!r} {axis}lo {axis}hi")
    out += ["0 0 0 xy xz yz", "", "Atoms # sphere", ""]
    k = 0
    for a in range(c):
        for b in range(c):
            for e in range(c):
                for w in atoms:
                    k += 1
                    # Unwrapped by the source's image flags, then shifted by whole periods: the
                    # replica keeps flags 0 (only the differences matter to edwards and LAMMPS).
                    x = [float(w[4 + d]) + length * int(w[7 + d]) for d in range(3)]
                    x = [(x[0] + a * length) % (c * length), (x[1] + b * length) % (c * length),
                         (x[2] + e * length) % (c * length)]
                    out.append(f"{k} {w[1]} {w[2]} {w[3]} {x[0]!r} {x[1]!r} {x[2]!r} 0 0 0")
    open(dst, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])

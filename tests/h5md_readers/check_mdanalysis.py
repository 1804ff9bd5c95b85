"""Opens edwards' H5MD files with MDAnalysis' H5MDReader and checks every frame against h5py.

Per frame: positions and velocities (MDAnalysis keeps float32: relative 1e-6), time and step,
and the box: MDAnalysis' cell (lengths and angles, from box/edges/value) turned back into edge
vectors must be edwards' rows a = (L, 0, 0), b = (0, L, 0), c = (0, yz, L), with yz the
Lees-Edwards offset (box/lees_edwards, the extra data) modulo L in [-L/2, L/2].

The values are in reduced units with no H5MD unit attribute, so the reader is opened with
convert_units=False (with True it asks for units it could convert, which reduced units are not).

MDAnalysis 2.4 also copies /observables/<name>/value[frame] of every observable into ts.data,
assuming observables are sampled with the frames. edwards keeps only run time series there (its
end-of-run results, lag series and profiles are under /results/series), so every frame of every
file must be read directly, by index and by iterating the reader; an observable with fewer rows
than the file has frames is a failure (it is what made MDAnalysis raise IndexError before).
Usage: check_mdanalysis.py FILE...
"""
import sys
import warnings

import h5py
import numpy as np

warnings.filterwarnings("ignore")
from MDAnalysis.coordinates.H5MD import H5MDReader  # noqa: E402
from MDAnalysis.lib.mdamath import triclinic_vectors  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        print("FAIL " + what)
        failures.append(what)


def expected_frame(p, k):
    edges = p["box/edges/value"][k]
    le = p["box/lees_edwards/value"][k]  # length, offset, strain, shear rate
    return {
        "x": p["position/value"][k], "v": p["velocity/value"][k], "edges": edges, "le": le,
        "time": p["position/time"][k], "step": p["position/step"][k],
    }


def check_frame(name, k, ts, e):
    where = f"{name} frame {k}"
    L, offset = e["le"][0], e["le"][1]
    rows = e["edges"]
    tilt = rows[2, 1]
    check(np.allclose(ts.positions, e["x"], rtol=1e-6, atol=1e-6 * L), f"{where}: positions")
    check(np.allclose(ts.velocities, e["v"], rtol=1e-6, atol=1e-12), f"{where}: velocities")
    check(abs(ts.time - e["time"]) <= 1e-12 * max(1.0, abs(e["time"])), f"{where}: time")
    check(ts.data["step"] == e["step"], f"{where}: step")
    want = np.array([[L, 0, 0], [0, L, 0], [0, tilt, L]])
    check(np.array_equal(rows, want), f"{where}: box/edges rows a = (L,0,0), b = (0,L,0), c = (0,yz,L): {rows}")
    apart = abs(tilt - offset) % L
    check(min(apart, L - apart) <= 1e-9 * L and abs(tilt) <= 0.5 * L * (1 + 1e-12),
          f"{where}: tilt {tilt} is the offset {offset} modulo L = {L}, within L/2")
    check(np.allclose(triclinic_vectors(ts.dimensions), want, rtol=1e-6, atol=1e-6 * L),
          f"{where}: MDAnalysis' cell {ts.dimensions} is the box")


def check_file(path):
    with h5py.File(path, "r") as f:
        p = f["particles/all"]
        frames = p["position/value"].shape[0]
        expected = [expected_frame(p, k) for k in range(frames)]
        check(all("unit" not in p[e]["value"].attrs for e in ("position", "velocity")),
              f"{path}: no unit attribute on reduced positions and velocities")
        check("reduced" in f["h5md/modules/units"].attrs["system"], f"{path}: /h5md/modules/units states the system")
        short = sorted(n for n, g in f.get("observables", {}).items() if g["value"].shape[0] < frames)
        check(not short, f"{path}: observables with fewer rows than its {frames} frames: {', '.join(short)}")
    reader = H5MDReader(path, convert_units=False)
    check(reader.n_frames == frames and reader.n_atoms == expected[0]["x"].shape[0],
          f"{path}: {reader.n_frames} frames of {reader.n_atoms} atoms")
    read = 0
    try:
        for k in range(frames):  # by index
            check_frame(path, k, reader[k], expected[k])
            read += 1
        iterated = 0
        for k, ts in enumerate(reader):  # and as a user loops over a trajectory
            check_frame(path, k, ts, expected[k])
            iterated += 1
        check(iterated == frames, f"{path}: iterating the reader gave {iterated} of {frames} frames")
    except IndexError as e:
        check(False, f"{path}: MDAnalysis failed at frame {read}: IndexError {e}")
    reader.close()
    tilts = ", ".join(f"{e['edges'][2, 1]:.4g}" for e in expected)
    print(f"{path}: {read} of {frames} frames read directly and by iteration, {expected[0]['x'].shape[0]} atoms, "
          f"tilts [{tilts}]")
    check(read == frames, f"{path}: every frame read")


for path in sys.argv[1:]:
    check_file(path)
if failures:
    sys.exit(f"check_mdanalysis: {len(failures)} checks failed")
print("check_mdanalysis: MDAnalysis' H5MDReader reads every file as h5py does")

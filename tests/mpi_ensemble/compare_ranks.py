#!/usr/bin/env python3
"""The MPI ensemble test: `edwards fdt --trajectories 3` on one process, under `mpirun -np 1` and
under `mpirun -np 2` (trajectories 0, 2 on rank 0 and 1 on rank 1) gives the same numbers, bit
for bit: every dataset and attribute under /results and /observables, the frames under
/particles, and every number of summary.json except the wall time. A run stopped on two ranks
continues on one, and one stopped on one continues on two, to the same numbers. The rank count is
recorded in /parameters (mpi_ranks). A sweep's points and table (over the rate: one packing,
prepared by rank 0; over the pressure: one per point, on its rank) are the same on one process and
on two ranks. An experiment that is not spread over ranks is refused under
mpirun, naming the subcommand and what is accepted.

usage: compare_ranks.py EDWARDS MPIRUN SCRATCH_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

edwards, mpirun, scratch = (os.path.abspath(a) for a in sys.argv[1:4])
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
# Open MPI refuses root without these (CI containers run as root); they change nothing otherwise.
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", EDWARDS_THREADS="1")
failures = []


def run(args, ranks=None, expect=0):
    cmd = ([mpirun, "-np", str(ranks), "--oversubscribe", edwards] if ranks else [edwards]) + args
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=scratch, env=env, capture_output=True, text=True)
    seconds = time.monotonic() - t0
    if p.returncode != expect:
        sys.exit(f"`{' '.join(cmd)}` exited {p.returncode}, expected {expect}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    out = next((f"{o} {args[args.index(o) + 1]}" for o in ("-o", "-d") if o in args), "")
    print(f"  {seconds:6.2f} s  {'mpirun -np ' + str(ranks) + ' ' if ranks else ''}edwards {args[0]} {out} "
          f"(exit {p.returncode})")
    return p


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def objects(f, top):
    """Every group and dataset under /top by its path (visititems stops at a callback's first non-None)."""
    found = {}

    def keep(name, obj):
        found[name] = obj

    if top in f:
        found[""] = f[top]
        f[top].visititems(keep)
    return found


def compare_h5(name_a, name_b):
    """Every dataset and attribute under /results, /observables, /particles: the same bits."""
    with h5py.File(os.path.join(scratch, name_a), "r") as fa, h5py.File(os.path.join(scratch, name_b), "r") as fb:
        count = 0
        for top in ("results", "observables", "particles"):
            objects_a, objects_b = objects(fa, top), objects(fb, top)
            if sorted(objects_a) != sorted(objects_b):
                failures.append(f"{name_a} vs {name_b}: /{top} holds different objects: "
                                f"{sorted(set(objects_a) ^ set(objects_b))[:5]}")
                continue
            for n, oa in objects_a.items():
                ob = objects_b[n]
                if isinstance(oa, h5py.Dataset) and not same(oa[()], ob[()]):
                    failures.append(f"{name_a} vs {name_b}: /{top}/{n} differs")
                if sorted(oa.attrs) != sorted(ob.attrs):
                    failures.append(f"{name_a} vs {name_b}: /{top}/{n} attributes differ in names")
                    continue
                for k in oa.attrs:
                    count += 1
                    if not same(oa.attrs[k], ob.attrs[k]):
                        failures.append(f"{name_a} vs {name_b}: /{top}/{n}@{k} = {oa.attrs[k]} vs {ob.attrs[k]}")
                count += isinstance(oa, h5py.Dataset)
        return count


# What may differ between the runs: the wall time, and the parameters that say how it was run.
ignored = {"seconds", "parameters", "command_line", "creation_time", "output"}


def compare_summary(name_a, name_b):
    def load(n):
        with open(os.path.join(scratch, n.replace(".h5", ".summary.json"))) as f:
            return json.load(f)

    def walk(a, b, at):
        if isinstance(a, dict) and isinstance(b, dict):
            if sorted(a) != sorted(b):
                failures.append(f"{name_a} vs {name_b}: summary {at} keys differ")
                return
            for k in a:
                if k not in ignored:
                    walk(a[k], b[k], f"{at}/{k}")
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            for i, (x, y) in enumerate(zip(a, b)):
                walk(x, y, f"{at}/{i}")
        elif not (a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))):
            failures.append(f"{name_a} vs {name_b}: summary {at} = {a} vs {b}")

    walk(load(name_a), load(name_b), "")


def parameter(name, key):
    with h5py.File(os.path.join(scratch, name), "r") as f:
        return f["parameters"].attrs[key] if key in f["parameters"].attrs else None


print("the packing:")
run(["pack", "--grains", "32", "--seed", "5", "-o", "packing.h5"])
fdt = ["fdt", "-i", "packing.h5", "--transient-strain", "0.005", "--origins", "3", "--window-strain", "0.01",
       "--lags", "8", "-f", "1.7e-5", "2.6e-5", "--twin", "--seed", "11", "--trajectories", "3", "--no-figures",
       "--progress-seconds", "0", "--checkpoint-seconds", "0"]

print("the same fdt run three ways:")
run(fdt + ["-o", "plain.h5"])
run(fdt + ["-o", "np1.h5"], ranks=1)
p2 = run(fdt + ["-o", "np2.h5"], ranks=2)
if p2.stdout.count("T_dyn") == 0 or p2.stdout.count("output          ") != 1:
    failures.append("mpirun -np 2: rank 0 alone prints the summary, once")
if "ranks           2 MPI ranks" not in p2.stdout:
    failures.append("mpirun -np 2: the summary names the rank count")

print("stopped on one rank count, continued on the other:")
run(fdt + ["-o", "stop2.h5", "--stop-after", "3000"], ranks=2, expect=75)
run(fdt + ["-o", "stop2.h5", "--restart", "stop2.ckpt.h5"])
run(fdt + ["-o", "stop1.h5", "--stop-after", "3000"], expect=75)
run(fdt + ["-o", "stop1.h5", "--restart", "stop1.ckpt.h5"], ranks=2)

compared = 0
for other in ("np1.h5", "np2.h5", "stop2.h5", "stop1.h5"):
    compared += compare_h5("plain.h5", other)
    compare_summary("plain.h5", other)
for name, ranks in (("plain.h5", 1), ("np1.h5", 1), ("np2.h5", 2)):
    if parameter(name, "mpi_ranks") != ranks:
        failures.append(f"{name}: /parameters@mpi_ranks = {parameter(name, 'mpi_ranks')}, expected {ranks}")
if parameter("stop1.h5", "restart_mpi_ranks") != 2:
    failures.append("stop1.h5: the restart on 2 ranks is not recorded (restart_mpi_ranks)")
with h5py.File(os.path.join(scratch, "plain.h5"), "r") as f:
    if f["results"].attrs["trajectories"] != 3 or f["results"].attrs["completed_origins"] != 9:
        failures.append("plain.h5: not 3 trajectories of 3 complete origins")

print("sweeps of two points on one process and on two ranks (point k on rank k mod 2):")
# Over the rate, rank 0 prepares the one packing; over the pressure, each rank its points' packings.
sweep = ["sweep", "--grains", "32", "--seed", "5", "--transient-strain", "0.005", "--origins", "3",
         "--window-strain", "0.01", "--lags", "8", "--twin", "--no-figures"]
for what, values in (("rate", ["2e-4", "1e-4"]), ("pressure", ["2e-4", "3.45e-4"])):
    one, two = f"sweep_{what}_1", f"sweep_{what}_2"
    run(sweep + ["--parameter", what, "--values"] + values + ["-d", one])
    run(sweep + ["--parameter", what, "--values"] + values + ["-d", two], ranks=2)
    for k in range(2):
        compared += compare_h5(f"{one}/point_{k:02d}.h5", f"{two}/point_{k:02d}.h5")
    with h5py.File(os.path.join(scratch, one, "sweep.h5"), "r") as fa, \
            h5py.File(os.path.join(scratch, two, "sweep.h5"), "r") as fb:
        for n, oa in objects(fa, "sweep").items():
            if isinstance(oa, h5py.Dataset):
                compared += 1
                if n not in fb["sweep"] or not same(oa[()], fb["sweep"][n][()]):
                    failures.append(f"{two}/sweep.h5: /sweep/{n} differs from one process")
            if n.startswith("points/") and oa.attrs.get("status") != "ok":
                failures.append(f"{one}/sweep.h5: /sweep/{n}@status = {oa.attrs.get('status')}")
            if n.startswith("points/") and fb["sweep"][n].attrs.get("status") != "ok":
                failures.append(f"{two}/sweep.h5: /sweep/{n}@status = {fb['sweep'][n].attrs.get('status')}")
        if fb["parameters"].attrs.get("mpi_ranks") != 2:
            failures.append(f"{two}/sweep.h5: /parameters@mpi_ranks is not 2")

print("refusals:")
bad = run(["pack", "--grains", "32", "-o", "bad.h5"], ranks=2, expect=2)
if "pack under an MPI launcher with 2 ranks" not in bad.stderr or "accepted: mpirun -np P for fdt, sweep" not in bad.stderr:
    failures.append(f"mpirun -np 2 edwards pack: the refusal does not say why and what is accepted:\n{bad.stderr}")

for f in failures:
    print("FAIL:", f)
print(f"{compared} datasets and attributes compared (4 fdt runs and 2 sweeps against one process); "
      f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)

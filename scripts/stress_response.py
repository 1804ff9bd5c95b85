#!/usr/bin/env python3
"""The stress field's thermodynamic check: two `edwards population --exchange-sweeps N` runs on the
same ladder and start, at stress fields h_a and h_b (`--exchange-stress-field`), sample
V(J) exp(-E/T* + h tau) with tau = -sigma_yz V. At fixed T*, d<tau>/dh = Var(tau) exactly, so the
change of <tau> between the runs must equal the integral of Var(tau) over h (the trapezoid of the
two runs' variances). Prints, per start and level, <E> and <tau> of both runs with errors over
ladders, the measured and the predicted change (its error from the variances' spread over
ladders), and their z; and, with --inherent FILE (a
population output with the shear's inherent structures), their E and tau, the targets.

Usage: scripts/python.sh scripts/stress_response.py RUN_A.h5 RUN_B.h5 [--inherent FILE.h5] [--json OUT.json]
(docs/tutorial.md 4c, "A stress field"; --json writes the table's numbers, per start and level).
"""
import argparse
import json
import math

import h5py
import numpy as np

COL_ENERGY, COL_SHEAR_STRESS = 0, 12  # population_column in modules/protocols/include/edwards/protocols/population.hpp


def volume(f):
    return float(f["particles/all/box/lees_edwards/value"][0][0]) ** 3


def levels(path):
    """Per start, per level: T*, and the samples' E and tau with the number of ladders."""
    with h5py.File(path, "r") as f:
        v, par = volume(f), f["parameters"].attrs
        out = {"h": float(par.get("exchange_stress_field", 0.0)), "ladders": int(par["replicas"]), "starts": {}}
        for start in ("random", "shear"):
            if f"results/{start}" not in f:
                continue
            rows = []
            k = 1
            while f"results/{start}/curve{k}" in f:
                g = f[f"results/{start}/curve{k}"]
                x = g["samples"][()]
                rows.append((float(g.attrs["T_star"]), x[:, COL_ENERGY], -x[:, COL_SHEAR_STRESS] * v))
                k += 1
            out["starts"][start] = rows
        return out


def mean_error(x, ladders):
    """Mean, and its error over the ladders (row i belongs to ladder i % ladders)."""
    means = np.array([x[l::ladders].mean() for l in range(ladders)])
    return x.mean(), means.std(ddof=1) / math.sqrt(ladders)


def variance_error(x, ladders):
    """Variance, and its error over the ladders (the spread of the ladders' own variances)."""
    variances = np.array([x[l::ladders].var() for l in range(ladders)])
    return x.var(), variances.std(ddof=1) / math.sqrt(ladders)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--inherent", help="a population output whose /results/shear_inherent are the targets")
    ap.add_argument("--json", help="write the numbers of the table here")
    args = ap.parse_args()
    table = {}
    a, b = levels(args.a), levels(args.b)
    dh = b["h"] - a["h"]
    if dh == 0.0:
        raise SystemExit(f"stress_response: both runs have h = {a['h']}; accepted: two different stress fields")
    if args.inherent:
        with h5py.File(args.inherent, "r") as f:
            s = f["results/shear_inherent/samples"][()]
            n, tau = len(s), -s[:, COL_SHEAR_STRESS] * volume(f)
            print(f"shear's inherent structures ({n} frames): E = {s[:, COL_ENERGY].mean():.4g} +- "
                  f"{s[:, COL_ENERGY].std(ddof=1) / math.sqrt(n):.2g}, tau = {tau.mean():.4g} +- "
                  f"{tau.std(ddof=1) / math.sqrt(n):.2g}")
    print(f"h: {a['h']:g} -> {b['h']:g}")
    for start in a["starts"]:
        if start not in b["starts"]:
            continue
        print(f"\n{start} start\n| T* | <E> (h_a) | <E> (h_b) | <tau> (h_a) | <tau> (h_b) | change | predicted | z |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        table[start] = []
        for (t, ea, ta), (tb, eb, tbb) in zip(a["starts"][start], b["starts"][start]):
            if not math.isclose(t, tb, rel_tol=1e-9):
                raise SystemExit(f"stress_response: levels differ (T* = {t:g} and {tb:g}); accepted: the same ladder")
            (ma, sa), (mb, sb) = mean_error(ea, a["ladders"]), mean_error(eb, b["ladders"])
            (qa, da), (qb, db) = mean_error(ta, a["ladders"]), mean_error(tbb, b["ladders"])
            change, err = qb - qa, math.hypot(da, db)
            # The prediction carries the variances' own errors: with them left out, a well-measured
            # change (hundreds of samples per level) looks inconsistent with a noisy variance.
            (va, dva), (vb, dvb) = variance_error(ta, a["ladders"]), variance_error(tbb, b["ladders"])
            predicted, predicted_err = 0.5 * (va + vb) * dh, 0.5 * math.hypot(dva, dvb) * abs(dh)
            both = math.hypot(err, predicted_err)
            z = (change - predicted) / both if both > 0 else float("nan")
            print(f"| {t:.4g} | {ma:.4g} +- {sa:.2g} | {mb:.4g} +- {sb:.2g} | {qa:.4g} +- {da:.2g} | {qb:.4g} +- {db:.2g} "
                  f"| {change:.4g} +- {err:.2g} | {predicted:.4g} +- {predicted_err:.2g} | {z:.2f} |")
            table[start].append({"t_star": t, "tau_a": qa, "tau_b": qb, "change": change, "change_error": err,
                                 "predicted": predicted, "predicted_error": predicted_err, "z": z})
    if args.json:
        with open(args.json, "w") as out:
            json.dump({"h_a": a["h"], "h_b": b["h"], "starts": table}, out, indent=1)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Checks that a reproduce report shows the numbers its stage files hold.

For every force and species of both fdt files, the report's T_dyn row must print the file's
/results/f<k>/<species> T_dyn (to the report's 4 digits); the Edwards part must list paths 1-3
with their final E; the HTML must embed every figure. Usage: check_report.py OUTPUT_DIR
"""
import os
import sys

import h5py

out = sys.argv[1]
md = open(os.path.join(out, "report.md")).read()
html = open(os.path.join(out, "report.html")).read()
failures = []
rows = 0
for name, label in (("fdt_frictionless.h5", "frictionless"), ("fdt_frictional.h5", "frictional (mu = 0.3)")):
    with h5py.File(os.path.join(out, name), "r") as f:
        for fg in sorted(g for g in f["results"] if g.startswith("f") and g[1:].isdigit()):
            force = float(f[f"results/{fg}"].attrs["force"])
            for sp in f[f"results/{fg}"]:
                t = float(f[f"results/{fg}/{sp}"].attrs["T_dyn"])
                row = f"| {label}: T_dyn, {sp} grains, f = {force:.2g} | {t:.3e} |"
                rows += 1
                if row not in md:
                    failures.append(f"missing or different: {row}")
with h5py.File(os.path.join(out, "anneal.h5"), "r") as f:
    for p in ("path1", "path2", "path3"):
        e = float(f[f"results/paths/{p}"].attrs["E"])
        if not any(line.startswith(f"| {p} |") and f"{e:.3e}" in line for line in md.splitlines()):
            failures.append(f"path row {p} with final E {e:.3e} not in the report")
# Population annealing: every point of every start's E_blocked(T*) curve in summary.json is a row.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from report_population import fmt  # noqa: E402
import json  # noqa: E402
summary = json.load(open(os.path.join(out, "population.summary.json")))
curve_rows = 0
for st in summary["starts"]:
    for c in st["e_blocked_curve"]:
        row = f"| {fmt(c['t_star'])} | {fmt(c.get('mean'), 5)} | {fmt(c.get('error'), 2)} |"
        curve_rows += 1
        if row not in md:
            failures.append(f"population curve row missing: {row} ({st['start']} start)")
if curve_rows < 6:
    failures.append(f"only {curve_rows} population curve rows (expected >= 6 per start)")
for key in ("t_edw", "t_edw_over_t_dyn", "e_blocked_curve", "ergodicity", "population", "units"):
    if key not in summary:
        failures.append(f"population.summary.json lacks '{key}'")
figures = [x for x in os.listdir(out) if x.endswith(".png")]
if html.count("data:image/png;base64,") != len(figures):
    failures.append(f"report.html embeds {html.count('data:image/png;base64,')} images, {len(figures)} PNGs exist")
if rows < 6:
    failures.append(f"only {rows} T_dyn rows checked (expected 4 forces x 2 species + 2 x 2)")
for x in failures:
    print("check_report:", x, file=sys.stderr)
print(f"check_report: {rows} T_dyn rows, 3 path rows, {curve_rows} population curve rows, {len(figures)} figures checked; "
      f"{len(failures)} failures")
sys.exit(1 if failures else 0)

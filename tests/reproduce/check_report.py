#!/usr/bin/env python3
"""Checks that a reproduce report shows the numbers its stage files hold, through summary.json.

summary.json (the report's only source) must embed every stage's summary, each with the header
(schema, code version, seed, units, parameters) and with the numbers of its HDF5 file: for every
force and species of both fdt files T_dyn, its error and the automatic window's T_dyn equal the
file's /results/f<k>/<species> attributes, and so do <E>, the pressure and the anneal's final E
per path. The report's T_dyn row must print the file's T_dyn (to the report's 4 digits); the
Edwards part must list paths 1-3 with their final E; rate_sweep must hold the rate sweep's
table (3 or more rates over a decade around the paper's, T_dyn and T_kin per species) and the
report a row per rate; the HTML must embed every figure.
Usage: check_report.py OUTPUT_DIR
"""
import json
import math
import os
import sys

import h5py

out = sys.argv[1]
md = open(os.path.join(out, "report.md")).read()
html = open(os.path.join(out, "report.html")).read()
failures = []
rows = 0
isotropy_rows = 0  # T_z / T_x rows of the pooled stage (fdt --axes xz)
run = json.load(open(os.path.join(out, "summary.json")))
if run.get("schema") != "edwards.summary/1" or run.get("subcommand") != "reproduce":
    failures.append(f"summary.json: schema {run.get('schema')}, subcommand {run.get('subcommand')}")


def stage(name):
    s = (run.get("stages", {}).get(name) or {}).get("summary")
    if not s:
        failures.append(f"summary.json: stage {name} has no summary ({(run.get('stages', {}).get(name) or {}).get('note')})")
        return {}
    for key in ("schema", "code_version", "seed", "units", "parameters"):
        if key not in s:
            failures.append(f"summary.json: stage {name} lacks '{key}'")
    if s.get("code_version") != run.get("code_version"):
        failures.append(f"summary.json: stage {name} made by {s.get('code_version')}, the run by {run.get('code_version')}")
    return s


def same(a, b, what):
    if a is None or b is None or not math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0):
        failures.append(f"{what}: summary.json {a}, HDF5 {b}")


for st in ("packing", "anneal", "shear_frames", "population", "exchange"):
    stage(st)
pooled_runs = (stage("pooled").get("parameters") or {}).get("inputs")
if not pooled_runs or int(pooled_runs) < 2:
    failures.append(f"pooled stage: {pooled_runs} independent runs (expected >= 2)")
# Each force is pooled over the packings (runs) that ran it (the full run's first packings alone
# run 1e-4), as many as pooled.h5's /results/f<k> runs; where there are four or more, the pool's
# errors at that force delete one packing at a time.
fewer = []  # the forces fewer packings ran, as the report's label names them
with h5py.File(os.path.join(out, "pooled.h5"), "r") as f:
    if int(f["results"].attrs.get("inputs", -1)) != int(pooled_runs or 0):
        failures.append(f"pooled.h5: /results inputs {f['results'].attrs.get('inputs')}, summary.json {pooled_runs}")
    forces = stage("pooled").get("forces", [])
    for k, fr in enumerate(forces):
        a = f[f"results/f{k}"].attrs if f"results/f{k}" in f else {}
        runs = int(a.get("runs", 0))
        if runs != int(fr.get("runs") or 0) or not 1 <= runs <= int(pooled_runs or 0):
            failures.append(f"pooled stage, force {k}: {fr.get('runs')} runs in summary.json, {runs} in pooled.h5, "
                            f"of {pooled_runs} inputs")
        if (fr.get("error_over") == "runs") != (runs >= 4) or int(a.get("error_over_runs", 0)) != int(runs >= 4):
            failures.append(f"pooled stage, force {k}: errors over {fr.get('error_over')} with {runs} runs "
                            "(expected over the runs exactly when there are 4 or more)")
        if runs != int(pooled_runs or 0):
            fewer.append(f"f = {float(a['force']):.2g}: {runs}")
    if int(pooled_runs or 0) >= 4 and not any(int(fr.get("runs") or 0) >= 4 for fr in forces):
        failures.append(f"pooled stage: {pooled_runs} packings, but no force pooled over 4 or more of them")
pooled_label = f"frictionless, {pooled_runs} packings pooled" + (f" ({', '.join(fewer)})" if fewer else "")
for name, label in (("fdt_frictionless.h5", "frictionless"), ("fdt_frictional.h5", "frictional (mu = 0.3)"),
                    ("pooled.h5", pooled_label)):
    js = stage(name[:-3])
    with h5py.File(os.path.join(out, name), "r") as f:
        r = f["results"].attrs
        same(js.get("energy_shear", {}).get("value"), r["energy_mean"], f"{name} <E>")
        same(js.get("pressure_during_shear", {}).get("value"), r["pressure"], f"{name} pressure")
        for fg in sorted(g for g in f["results"] if g.startswith("f") and g[1:].isdigit()):
            jf = js.get("forces", [])[int(fg[1:])] if int(fg[1:]) < len(js.get("forces", [])) else {}
            for sp in f[f"results/{fg}"]:
                if sp == "isotropy":  # T_z / T_x per species (--axes xz), checked below
                    continue
                a, ja = f[f"results/{fg}/{sp}"].attrs, jf.get("species", {}).get(sp, {})
                same(ja.get("t_dyn", {}).get("value"), a["T_dyn"], f"{name} {fg} {sp} T_dyn")
                same(ja.get("t_dyn", {}).get("error"), a["T_dyn_error"], f"{name} {fg} {sp} T_dyn error")
                same(ja.get("t_dyn_auto", {}).get("value"), a["T_dyn_auto"], f"{name} {fg} {sp} T_dyn auto")
    with h5py.File(os.path.join(out, name), "r") as f:
        for fg in sorted(g for g in f["results"] if g.startswith("f") and g[1:].isdigit()):
            force = float(f[f"results/{fg}"].attrs["force"])
            for sp in f[f"results/{fg}"]:
                if sp == "isotropy":
                    for iso in f[f"results/{fg}/isotropy"]:
                        r = float(f[f"results/{fg}/isotropy/{iso}"].attrs["T_z_over_T_x"])
                        row = f"| {label}: isotropy T_dyn(z) / T_dyn(x), {iso} grains, f = {force:.2g} | {r:.3f} |"
                        isotropy_rows += 1
                        if row not in md:
                            failures.append(f"missing or different: {row}")
                    continue
                t = float(f[f"results/{fg}/{sp}"].attrs["T_dyn"])
                if sp.endswith(("_x", "_z")):  # one axis alone (--axes xz)
                    row = f"| {label}: T_dyn along {sp[-1]} alone, {sp[:-2]} grains, f = {force:.2g} | {t:.3e} |"
                else:
                    row = f"| {label}: T_dyn, {sp} grains, f = {force:.2g} | {t:.3e} |"
                    rows += 1
                if row not in md:
                    failures.append(f"missing or different: {row}")
with h5py.File(os.path.join(out, "anneal.h5"), "r") as f:
    jpaths = {p["name"]: p for p in stage("anneal").get("paths", [])}
    for p in ("path1", "path2", "path3"):
        e = float(f[f"results/paths/{p}"].attrs["E"])
        same(jpaths.get(p, {}).get("energy"), e, f"anneal {p} final E")
        if not any(line.startswith(f"| {p} |") and f"{e:.3e}" in line for line in md.splitlines()):
            failures.append(f"path row {p} with final E {e:.3e} not in the report")
# Population annealing: every point of every start's E_blocked(T*) curve in summary.json is a row.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from report_population import fmt  # noqa: E402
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
# Replica exchange: every level of every start is a row of its section, and its diagnostics are there.
exchange = json.load(open(os.path.join(out, "exchange.summary.json")))
if "replica exchange" not in exchange.get("population", {}).get("sampler", ""):
    failures.append(f"exchange.summary.json: sampler {exchange.get('population', {}).get('sampler')}")
section = md.split("## Edwards' measure by replica exchange over blocked states", 1)
if len(section) != 2:
    failures.append("report: no replica-exchange section")
else:
    for st in exchange["starts"]:
        for c in st["e_blocked_curve"]:
            row = f"| {fmt(c['t_star'])} | {fmt(c.get('mean'), 5)} | {fmt(c.get('error'), 2)} |"
            if row not in section[1]:
                failures.append(f"exchange curve row missing: {row} ({st['start']} start)")
    for st in exchange.get("exchange", {}).get("starts", []):
        if f"{st['start']} start: {st['sweeps']} sweeps, {st['trials']} trials" not in section[1]:
            failures.append(f"exchange diagnostics of the {st['start']} start missing")
    # The ergodicity test's family verdicts (Welch + Holm), one per compared quantity, in the report.
    verdicts = exchange.get("ergodicity_test") or {}
    if exchange.get("ergodicity") and set(verdicts) != {c["quantity"] for c in exchange["ergodicity"]}:
        failures.append(f"exchange.summary.json: ergodicity_test covers {sorted(verdicts)}")
    for q, v in verdicts.items():
        if f"- {q}: {v.get('within_2_sigma')} of {v.get('points')} points within 2 sigma" not in section[1]:
            failures.append(f"report: the ergodicity verdict on {q} missing")
# The rate sweep (the quasi-static plateau): summary.json's rate_sweep holds, per rate, the numbers
# of the sweep's own table (rate_sweep/sweep.h5), the rates span a decade around the paper's
# (1e-4 in its units), both unit systems agree with the conversion, and the report shows a row per
# rate with its T_dyn.
rate_sweep = run.get("rate_sweep") or []
stage("rate_sweep")
if len(rate_sweep) < 3:
    failures.append(f"summary.json: rate_sweep has {len(rate_sweep)} rates (expected >= 3)")
with h5py.File(os.path.join(out, "rate_sweep", "sweep.h5"), "r") as f:
    col = {k: f["sweep"][k][()] for k in f["sweep"] if k != "points"}
    length = float(run["units"]["paper_length_in_R_u"])
    if len(rate_sweep) != len(col["value"]):
        failures.append(f"rate_sweep: {len(rate_sweep)} entries, sweep.h5 {len(col['value'])} points")
    for k, r in enumerate(rate_sweep[:len(col["value"])]):
        same(r.get("rate"), col["value"][k], f"rate_sweep[{k}] rate")
        same(r.get("rate_paper_units"), r.get("rate", 0) * length, f"rate_sweep[{k}] rate in paper units")
        if r.get("status") != "ok":
            failures.append(f"rate_sweep[{k}]: status {r.get('status')}")
        for sp in ("large", "small"):
            same(r["t_dyn"][sp]["value"], col[f"T_dyn_{sp}"][k], f"rate_sweep[{k}] T_dyn {sp}")
            same(r["t_dyn"][sp]["error"], col[f"T_dyn_{sp}_error"][k], f"rate_sweep[{k}] T_dyn error {sp}")
            same(r["t_dyn_paper_units"][sp]["value"], col[f"T_dyn_{sp}"][k] / length**3, f"rate_sweep[{k}] T_dyn paper {sp}")
            same(r["t_kin_x"][sp]["value"], col[f"T_kin_x_{sp}"][k], f"rate_sweep[{k}] T_kin {sp}")
            if not r["t_kin_x"][sp]["error"] > 0:
                failures.append(f"rate_sweep[{k}] T_kin {sp}: error {r['t_kin_x'][sp]['error']}")
        row = f"| {float(r['rate']):.2e} | {float(r['rate_paper_units']):.2e} | {float(r['t_dyn']['large']['value']):.2e} +- "
        if row not in md:
            failures.append(f"rate sweep row missing: {row}")
    rates = [float(r["rate_paper_units"]) for r in rate_sweep]
    if rates and not (min(rates) <= 1e-4 <= max(rates) and max(rates) >= 10 * min(rates)):
        failures.append(f"rate_sweep: paper-unit rates {rates} do not span a decade around 1e-4")
figures = [x for x in os.listdir(out) if x.endswith(".png")]
if html.count("data:image/png;base64,") != len(figures):
    failures.append(f"report.html embeds {html.count('data:image/png;base64,')} images, {len(figures)} PNGs exist")
if isotropy_rows < 2:
    failures.append(f"only {isotropy_rows} isotropy rows (the pooled stage runs x and z: 2 species per force)")
if rows < 6:
    failures.append(f"only {rows} T_dyn rows checked (expected 4 forces x 2 species + 2 x 2)")
for x in failures:
    print("check_report:", x, file=sys.stderr)
print(f"check_report: {rows} T_dyn rows, {isotropy_rows} isotropy rows, 3 path rows, {curve_rows} population curve rows, {len(rate_sweep)} rate-sweep "
      f"rows, {len(figures)} figures checked; "
      f"{len(failures)} failures")
sys.exit(1 if failures else 0)

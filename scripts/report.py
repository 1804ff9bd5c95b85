#!/usr/bin/env python3
"""Writes report.md and report.html for an `edwards reproduce` output directory.

Every number comes from the stages' HDF5 files (their /results attributes); the paper's values
are the only constants here. Usage: scripts/python.sh scripts/report.py OUTPUT_DIR
"""
import base64
import html
import json
import os
import sys

import h5py
import numpy as np

from report_population import population_html, population_rows, population_sections

PAPER = {
    "T_dyn_frictionless": "2.8e-5 (both species, both f)",
    "T_dyn_frictional": "1.2e-4 (both species)",
    "E_shear": "8.4e-4",
    "T_kin": "about 100 times smaller than T_dyn, species dependent",
    "T_Edw": "equal to T_dyn",
    "z": "about 7",
    "pressure": "about 10 MPa",
}
G_PA = 29e9  # glass, the unit of pressure


def attrs(path, group):
    """Attributes of a group as a dict, {} if the file or group is missing."""
    if not os.path.exists(path):
        return {}
    with h5py.File(path, "r") as f:
        if group not in f:
            return {}
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f[group].attrs.items()}


def groups(path, group):
    if not os.path.exists(path):
        return []
    with h5py.File(path, "r") as f:
        return list(f[group].keys()) if group in f else []


def num(x, digits=3):
    try:
        return f"{float(x):.{digits}e}"
    except (TypeError, ValueError):
        return str(x)


def unresolved(value, error):
    """A flag for an estimate that is not a measurement of a temperature: not positive, or with an
    error above half its value. (The jackknife error of a slope understates its spread when the
    response is noisy, so a small error on a negative value is no reassurance.)"""
    try:
        v, e = float(value), float(error)
    except (TypeError, ValueError):
        return ""
    if not v > 0:
        return " (unresolved: not positive)"
    if e > 0.5 * v:
        return " (unresolved: error > 50 %)"
    return ""


# The paper's units (docs/units.md): R_u = R1 + R2 = 1.714 R1, same G and rho. Temperatures and
# energies scale with R_u^3, forces with R_u^2.
PAPER_LENGTH = 1.0 + 0.075 / 0.105


def fdt_rows(path, label, paper):
    """The T_dyn section: per force and species T_dyn over the fixed late window (the headline,
    in reduced units R_u = R1, then in the paper's units R_u = R1 + R2 beside the paper's value),
    the automatic window's estimate beside it, the species ratio with its error (both windows),
    the error test over trajectories, the force ratios, T_kin, <E> and the pressure."""
    rows = []
    res = groups(path, "results")
    forces = sorted(g for g in res if g.startswith("f") and g[1:].isdigit())
    kinetic = {sp: attrs(path, f"results/kinetic/{sp}") for sp in groups(path, "results/kinetic")}
    top = attrs(path, "results")
    traj = int(top.get("trajectories", 1))
    to_paper = PAPER_LENGTH ** -3
    for fg in forces:
        fa = attrs(path, f"results/{fg}")
        f = float(fa.get("force", float("nan")))
        over = (f"jackknife over {int(fa.get('trajectories', traj))} trajectories" if int(fa.get("error_over_trajectories", 0))
                else f"jackknife over {int(fa.get('realisations', 0))} origins")
        for sp in groups(path, f"results/{fg}"):
            a = attrs(path, f"results/{fg}/{sp}")
            t, e = a.get("T_dyn"), a.get("T_dyn_error")
            rows.append((f"{label}: T_dyn, {sp} grains, f = {f:.2g}", num(t),
                         num(e, 1) + unresolved(t, e), f"(R_u = R1; fixed window [{float(a.get('t_min', 0)):.0f}, "
                         f"{float(a.get('t_max', 0)):.0f}], {over}; paper units below)"))
            if "T_dyn_paper" in a:
                rows.append((f"{label}: T_dyn in paper units (R_u = R1 + R2), {sp} grains, f = {f * PAPER_LENGTH ** -2:.2g}",
                             num(a["T_dyn_paper"]), num(a["T_dyn_error_paper"], 1), paper))
            if "T_dyn_auto" in a:
                same = "consistent with the fixed window" if int(a.get("window_consistent", 1)) else \
                    "differs from the fixed window by > 2 sigma: the curve is not straight over the last half"
                rows.append((f"{label}: T_dyn over the automatic window (from t = {float(a['T_dyn_auto_t_min']):.0f}), "
                             f"{sp} grains, f = {f:.2g}", num(a["T_dyn_auto"]),
                             num(a["T_dyn_auto_error"], 1) + unresolved(a["T_dyn_auto"], a["T_dyn_auto_error"]), same))
            if "trajectory_scatter" in a:
                sc, rms = float(a["trajectory_scatter"]), float(a["trajectory_error_rms"])
                rows.append((f"{label}: error test, {sp} grains, f = {f:.2g}: scatter of T_dyn over "
                             f"{int(a['trajectory_count'])} trajectories / their rms jackknife error",
                             f"{sc / rms:.2f}" if rms > 0 else "nan", "", "1 (within 1.5: errors trusted)"))
        if "species_ratio" in fa:
            rows.append((f"{label}: T_dyn(large) / T_dyn(small), f = {f:.2g}", f"{fa['species_ratio']:.3f}",
                         f"{fa['species_ratio_error']:.3f}", "1 (the same in both unit systems)"))
        if "species_ratio_auto" in fa:
            rows.append((f"{label}: T_dyn(large) / T_dyn(small) over the automatic window, f = {f:.2g}",
                         f"{fa['species_ratio_auto']:.3f}", f"{fa['species_ratio_auto_error']:.3f}", "1"))
    for g in groups(path, "results"):
        if g.startswith("force_ratio"):
            for sp in groups(path, f"results/{g}"):
                a = attrs(path, f"results/{g}/{sp}")
                rows.append((f"{label}: T_dyn(f_a) / T_dyn(f_b), {sp} grains ({g[12:]})", f"{a['ratio']:.3f}",
                             f"{a['ratio_error']:.3f}", "1"))
    for sp, a in kinetic.items():
        rows.append((f"{label}: T_kin (x), {sp} grains", num(a.get("T_kin_x")),
                     f"paper units {num(float(a.get('T_kin_x', 0)) * to_paper)}", PAPER["T_kin"]))
    r = top
    if r:
        rows.append((f"{label}: <E> during shear", num(r.get("energy_mean")),
                     f"sd {num(r.get('energy_sd'), 1)}; paper units {num(float(r.get('energy_mean', 0)) * to_paper)}",
                     PAPER["E_shear"] + " (paper units)" if label == "frictionless" else "(given for frictionless grains only)"))
        rows.append((f"{label}: pressure during shear (MPa)", f"{float(r.get('pressure', 0)) * G_PA / 1e6:.2f}", "", ""))
    return rows


PATH_PAPER = {  # where the paper's Fig. 3 finds each path's final E, relative to the shear E
    "path1": "inside the shear E distribution",
    "path2": "below it (T* too low)",
    "path3": "above it (T* too high)",
    "route2": "as path 1 (path independence)",
    "path1_replica": "as path 1 (same route)",
}


def yes_no(x):
    return "yes" if x and int(x) else "no"


def anneal_rows(path):
    """The Edwards experiment's headline numbers for the main table."""
    rows = []
    r = attrs(path, "results")
    if not r:
        return rows
    prm = attrs(path, "parameters")
    source = prm.get("t_dyn_source", "?")
    if "t_dyn_fallback" in prm:
        source = "paper's value (" + str(prm["t_dyn_fallback"]) + ")"
    rows.append(("Edwards: T_dyn setting the path endpoints", num(r.get("T_dyn")), num(r.get("T_dyn_error"), 1),
                 f"source: {source}"))
    rows.append(("Edwards: <E> during shear (reference)", num(r.get("energy_mean")),
                 f"{num(r.get('energy_mean_error'), 1)} (sd {num(r.get('energy_sd'), 1)})", PAPER["E_shear"]))
    t = attrs(path, "results/T_Edw")
    if t:
        if int(t.get("found", 0)):
            rows.append(("Edwards: T_Edw (annealed E = <E>)", num(t.get("T_Edw")), num(t.get("T_Edw_error"), 1),
                         PAPER["T_Edw"]))
            rows.append(("Edwards: T_Edw / T_dyn", f"{float(t.get('ratio_to_T_dyn')):.3f}",
                         f"{float(t.get('ratio_to_T_dyn_error')):.3f}", "1"))
        else:
            rows.append(("Edwards: T_Edw (annealed E = <E>)", "not found", "", PAPER["T_Edw"]))
            rows.append(("Edwards: why T_Edw was not found", str(t.get("note", "")), "", ""))
    pi = attrs(path, "results/path_independence")
    if pi:
        rows.append(("Edwards: route 2 minus path 1, final E", num(pi.get("difference")), num(pi.get("error"), 1),
                     "0 (path independence)"))
        rows.append(("Edwards: path independence (|z| < 2)", f"{yes_no(pi.get('agree'))}, z = {float(pi['z']):.2f}",
                     "", "yes"))
    a = attrs(path, "results/A")
    if "equilibration_E_first_half" in r:
        rows.append(("Edwards: E at A, first / second half of the equilibration",
                     f"{num(r['equilibration_E_first_half'])} / {num(r['equilibration_E_second_half'])}",
                     f"{num(r.get('equilibration_E_first_half_error'), 1)} / "
                     f"{num(r.get('equilibration_E_second_half_error'), 1)}", "equal (equilibrated)"))
        rows.append(("Edwards: E_block at A / equipartition (3N/2) T_aux",
                     f"{float(r.get('equilibration_E_block_over_equipartition', 0)):.3f}", "", "1"))
    if a:
        rows.append(("Edwards: unbalanced grains at A / at B",
                     f"{float(a.get('unbalanced_fraction', 0)):.3f} / "
                     f"{float(attrs(path, 'results/B').get('unbalanced_fraction', 0)):.3f}", "", ""))
    return rows


def anneal_paths(path):
    """One row per path: where its final E falls against the shear E distribution."""
    out = []
    for g in groups(path, "results/paths"):
        a = attrs(path, f"results/paths/{g}")
        out.append((g, str(a.get("description", "")), num(a.get("T_star_end")), num(a.get("E_before_quench")),
                    num(a.get("E")), f"{float(a.get('z_score', float('nan'))):.2f}",
                    f"{float(a.get('percentile', float('nan'))):.0f}", yes_no(a.get("blocked")),
                    f"{float(a.get('max_force_ratio', float('nan'))):.2g}", PATH_PAPER.get(g, "")))
    order = {k: n for n, k in enumerate(["path1", "path2", "path3", "route2", "path1_replica"])}
    return sorted(out, key=lambda row: (order.get(row[0], 2.5), row[0]))


PATH_HEAD = ["path", "route", "T* at the end", "E before the quench", "final E", "z vs shear E",
             "percentile of shear E", "blocked", "max |F_a| / mean f", "paper"]


def parameters(path):
    a = attrs(path, "parameters")
    return ", ".join(f"{k} = {v}" for k, v in a.items() if k != "species")


def main(out):
    timings = json.load(open(os.path.join(out, "timings.json"))) if os.path.exists(os.path.join(out, "timings.json")) else {}
    pk = attrs(os.path.join(out, "packing.h5"), "parameters")
    rows = []
    if pk:
        rows.append(("packing: volume fraction", f"{pk.get('measured_fraction', 0):.4f}", "", "above 0.64"))
        rows.append(("packing: pressure (MPa, glass)", f"{pk.get('measured_pressure', 0) * G_PA / 1e6:.2f}", "",
                     PAPER["pressure"]))
        rows.append(("packing: coordination z / without rattlers",
                     f"{pk.get('coordination', 0):.2f} / {pk.get('coordination_no_rattlers', 0):.2f}", "", PAPER["z"]))
    rows += fdt_rows(os.path.join(out, "fdt_frictionless.h5"), "frictionless", PAPER["T_dyn_frictionless"])
    rows += fdt_rows(os.path.join(out, "fdt_frictional.h5"), "frictional (mu = 0.3)", PAPER["T_dyn_frictional"])
    rows += anneal_rows(os.path.join(out, "anneal.h5"))
    paths = anneal_paths(os.path.join(out, "anneal.h5"))
    rows += population_rows(out)

    figures = sorted(f for f in os.listdir(out) if f.endswith(".png"))
    files = ["packing.h5", "fdt_frictionless.h5", "fdt_frictional.h5", "anneal.h5", "population.h5"]
    version = attrs(os.path.join(out, "packing.h5"), "").get("code_version", timings.get("code_version", "?"))

    md = ["# Makse & Kurchan (2002) reproduced by edwards", "",
          f"Code version {timings.get('code_version', version)}, seed {timings.get('seed', '?')}, "
          f"{'quick' if timings.get('quick') else 'full'} run. Every number below was read from the stage files "
          "in this directory; errors are one standard error (jackknife over independent trajectories, or over time origins "
          "for one trajectory). A T_dyn marked "
          "unresolved is noise, not a temperature (docs/tutorial.md, \"Choosing f\").", "",
          "| quantity | measured | error | paper |", "| --- | --- | --- | --- |"]
    md += [f"| {q} | {v} | {e} | {p} |" for q, v, e, p in rows]
    if paths:
        md += ["", "## Edwards annealing: the paths", "",
               "Final E of each annealed path against the distribution of E during shear (z = (E - <E>) / sd). "
               "Blocked: every grain's unbalanced force below the tolerance times the mean contact force.", "",
               "| " + " | ".join(PATH_HEAD) + " |", "|" + " --- |" * len(PATH_HEAD)]
        md += ["| " + " | ".join(row) + " |" for row in paths]
    md += population_sections(out)
    md += ["", "## Time per stage", "", "| stage | seconds |", "| --- | --- |"]
    md += [f"| {s['stage']} | {s['seconds']:.1f} |" for s in timings.get("stages", [])]
    md += ["", "## Parameters", ""]
    for f in files:
        if os.path.exists(os.path.join(out, f)):
            md += [f"- `{f}`: {parameters(os.path.join(out, f))}"]
    md += ["", "## Figures", ""] + [f"![{f}]({f})" for f in figures]
    open(os.path.join(out, "report.md"), "w").write("\n".join(md) + "\n")

    h = ["<!doctype html><html><head><meta charset='utf-8'><title>edwards report</title>",
         "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}td,th{border:1px solid #ccc;padding:3px 8px}"
         "table{border-collapse:collapse}img{max-width:100%}</style></head><body>",
         "<h1>Makse &amp; Kurchan (2002) reproduced by edwards</h1>", f"<p>{html.escape(md[2])}</p>",
         "<table><tr><th>quantity</th><th>measured</th><th>error</th><th>paper</th></tr>"]
    h += [f"<tr><td>{html.escape(q)}</td><td>{v}</td><td>{e}</td><td>{html.escape(p)}</td></tr>" for q, v, e, p in rows]
    h += ["</table>"]
    if paths:
        h += ["<h2>Edwards annealing: the paths</h2><table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in PATH_HEAD)
              + "</tr>"]
        h += ["<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in paths]
        h += ["</table>"]
    h += population_html(out)
    h += ["<h2>Time per stage</h2><table>"]
    h += [f"<tr><td>{html.escape(s['stage'])}</td><td>{s['seconds']:.1f} s</td></tr>" for s in timings.get("stages", [])]
    h += ["</table><h2>Parameters</h2><ul>"]
    for f in files:
        if os.path.exists(os.path.join(out, f)):
            h += [f"<li><code>{f}</code>: {html.escape(parameters(os.path.join(out, f)))}</li>"]
    h += ["</ul><h2>Figures</h2>"]
    for f in figures:
        data = base64.b64encode(open(os.path.join(out, f), "rb").read()).decode()
        h += [f"<h3>{f}</h3><img src='data:image/png;base64,{data}'>"]
    h += ["</body></html>"]
    open(os.path.join(out, "report.html"), "w").write("\n".join(h))
    print(f"report: {len(rows)} measured numbers, {len(figures)} figures")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")

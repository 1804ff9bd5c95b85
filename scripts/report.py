#!/usr/bin/env python3
"""Writes report.md and report.html for an `edwards reproduce` output directory.

Every number comes from the run's summary.json (docs/reference/summary.md), which embeds every
stage's <stem>.summary.json (the same numbers as the stage files' /results); the paper's values
are the only constants here. Usage: scripts/python.sh scripts/report.py OUTPUT_DIR
"""
import base64
import html
import json
import os
import sys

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


def load_summary(out):
    """The run's summary.json (written by `edwards reproduce`): every stage's summary embedded."""
    path = os.path.join(out, "summary.json")
    if not os.path.exists(path):
        sys.exit(f"report: {path} is missing; accepted: the output directory of `edwards reproduce`")
    return json.load(open(path))


def stage(summary, name):
    """One stage's own summary (its <stem>.summary.json, embedded), {} when the stage left none."""
    return (summary.get("stages", {}).get(name) or {}).get("summary") or {}


def value(d, key="value"):
    return (d or {}).get(key)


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


def fdt_rows(s, label, paper):
    """The T_dyn section from an fdt stage's summary: per force and species T_dyn over the fixed
    late window (the headline, in reduced units R_u = R1, then in the paper's units R_u = R1 + R2
    beside the paper's value), the automatic window's estimate beside it, the species ratio with
    its error (both windows), the error test over trajectories, the force ratios, T_kin, <E> and
    the pressure."""
    rows = []
    if not s:
        return rows
    for fr in s.get("forces", []):
        f = fr["force"]
        pooled = s.get("subcommand") == "pool"
        over = {"runs": f"jackknife over {fr.get('runs')} packings (runs)",
                "trajectories": f"jackknife over {fr['trajectories']} trajectories"
                                + (f" of {fr['runs']} packings (fewer than 4 ran this force)" if pooled and "runs" in fr
                                   else "" if pooled else " of one packing: this packing's T_dyn, "
                                   "whose offset from other packings' the pooled rows include")}.get(
                    fr.get("error_over"), f"jackknife over {fr['realisations']} origins")
        axes = s.get("axes", "x")
        for sp, a in fr.get("species", {}).items():
            t, e = value(a["t_dyn"]), value(a["t_dyn"], "error")
            w = a.get("window", {})
            if sp.endswith(("_x", "_z")) and axes == "xz":  # one axis alone, beside the two axes' mean
                species, axis = sp[:-2], sp[-1]
                rows.append((f"{label}: T_dyn along {axis} alone, {species} grains, f = {f:.2g}", num(t),
                             num(e, 1) + unresolved(t, e),
                             f"paper units {num(value(a['t_dyn_paper_units']))} +- "
                             f"{num(value(a['t_dyn_paper_units'], 'error'), 1)}"
                             + (" (the paper's axis)" if axis == "x" else " (the gradient direction)")))
                continue
            both = "the mean of the x and z curves; " if axes == "xz" else ""
            rows.append((f"{label}: T_dyn, {sp} grains, f = {f:.2g}", num(t),
                         num(e, 1) + unresolved(t, e), f"({both}R_u = R1; fixed window [{float(w.get('t_min') or 0):.0f}, "
                         f"{float(w.get('t_max') or 0):.0f}], {over}; paper units below)"))
            tp = a["t_dyn_paper_units"]
            rows.append((f"{label}: T_dyn in paper units (R_u = R1 + R2), {sp} grains, f = {fr['force_paper_units']:.2g}",
                         num(value(tp)), num(value(tp, "error"), 1), paper))
            same = "consistent with the fixed window" if a.get("window_consistent", True) else \
                "differs from the fixed window by > 2 sigma: the curve is not straight over the last half"
            ta, ea = value(a["t_dyn_auto"]), value(a["t_dyn_auto"], "error")
            rows.append((f"{label}: T_dyn over the automatic window (from t = "
                         f"{float(a['t_dyn_auto_window']['t_min'] or 0):.0f}), {sp} grains, f = {f:.2g}", num(ta),
                         num(ea, 1) + unresolved(ta, ea), same))
            for key, what in (("trajectory_scatter", "trajectories"), ("run_scatter", "independent runs (packings)")):
                sc = a.get(key)
                if sc:
                    scatter, rms = sc.get("scatter"), sc.get("rms_error")
                    rows.append((f"{label}: error test, {sp} grains, f = {f:.2g}: scatter of T_dyn over "
                                 f"{sc['count']} {what} / their rms jackknife error",
                                 f"{scatter / rms:.2f}" if scatter is not None and rms else "nan", "",
                                 "1 (within 1.5: errors trusted)"))
        if "species_ratio" in fr:
            r = fr["species_ratio"]
            rows.append((f"{label}: T_dyn(large) / T_dyn(small), f = {f:.2g}", fix(value(r)), fix(value(r, "error")),
                         "1 (the same in both unit systems)"))
            rt = fr.get("species_ratio_by_trajectory")
            if rt:
                rows.append((f"{label}: T_dyn(large) / T_dyn(small), f = {f:.2g}, jackknife over "
                             f"{fr['trajectories']} trajectories instead", fix(value(rt)), fix(value(rt, "error")),
                             "(the trajectories of one packing share its offset of T_dyn; the ratio mostly not)"))
            r = fr["species_ratio_auto"]
            rows.append((f"{label}: T_dyn(large) / T_dyn(small) over the automatic window, f = {f:.2g}",
                         fix(value(r)), fix(value(r, "error")), "1"))
            for axis, r in fr.get("species_ratio_by_axis", {}).items():
                rows.append((f"{label}: T_dyn(large) / T_dyn(small) along {axis} alone, f = {f:.2g}",
                             fix(value(r)), fix(value(r, "error")), "1" + (" (the paper's axis)" if axis == "x" else "")))
        for sp, iso in fr.get("isotropy", {}).items():
            r = iso["t_z_over_t_x"]
            rows.append((f"{label}: isotropy T_dyn(z) / T_dyn(x), {sp} grains, f = {f:.2g}", fix(value(r)),
                         fix(value(r, "error")),
                         "1 (one temperature for every axis; " + ("agree within 2 sigma)" if iso.get("agree_2_sigma")
                                                                  else "differ by more than 2 sigma)")))
    for fr in s.get("force_ratios", []):
        for sp, a in fr.get("species", {}).items():
            rows.append((f"{label}: T_dyn(f_a) / T_dyn(f_b), {sp} grains (f{fr['force_a']}_f{fr['force_b']})",
                         fix(value(a)), fix(value(a, "error")), "1"))
    for sp, a in s.get("t_kin_x", {}).items():
        rows.append((f"{label}: T_kin (x), {sp} grains", num(value(a)),
                     f"paper units {num(value(s['t_kin_x_paper_units'][sp]))}", PAPER["T_kin"]))
    e = s.get("energy_shear")
    if e:
        rows.append((f"{label}: <E> during shear", num(value(e)),
                     f"{num(value(e, 'error'), 1)} (sd {num(s.get('energy_shear_sd'), 1)}); paper units "
                     f"{num(value(s['energy_shear_paper_units']))}",
                     PAPER["E_shear"] + " (paper units)" if label.startswith("frictionless") else "(given for frictionless grains only)"))
        p = s["pressure_during_shear_mpa"]
        rows.append((f"{label}: pressure during shear (MPa)", fix(value(p), 2), fix(value(p, "error"), 2),
                     "about 10 MPa (within a factor 2)"))
    return rows


PATH_PAPER = {  # where the paper's Fig. 3 finds each path's final E, relative to the shear E
    "path1": "inside the shear E distribution",
    "path2": "below it (T* too low)",
    "path3": "above it (T* too high)",
    "route2": "as path 1 (path independence)",
    "path1_replica": "as path 1 (same route)",
}


def yes_no(x):
    return "yes" if x else "no"


def fix(x, digits=3):
    return "nan" if x is None else f"{float(x):.{digits}f}"


def anneal_rows(s):
    """The Edwards experiment's headline numbers for the main table, from anneal's summary."""
    rows = []
    if not s:
        return rows
    prm = s.get("parameters", {})
    source = prm.get("t_dyn_source", "?")
    if "t_dyn_fallback" in prm:
        source = "paper's value (" + str(prm["t_dyn_fallback"]) + ")"
    rows.append(("Edwards: T_dyn setting the path endpoints", num(value(s["t_dyn"])), num(value(s["t_dyn"], "error"), 1),
                 f"source: {source}"))
    e = s["energy_shear"]
    rows.append(("Edwards: <E> during shear (reference)", num(value(e)),
                 f"{num(value(e, 'error'), 1)} (sd {num(s.get('energy_shear_sd'), 1)})", PAPER["E_shear"]))
    if s.get("t_edw_found"):
        rows.append(("Edwards: T_Edw (annealed E = <E>)", num(value(s["t_edw"])), num(value(s["t_edw"], "error"), 1),
                     PAPER["T_Edw"]))
        rows.append(("Edwards: T_Edw / T_dyn", fix(value(s["t_edw_over_t_dyn"])),
                     fix(value(s["t_edw_over_t_dyn"], "error")), "1"))
    else:
        rows.append(("Edwards: T_Edw (annealed E = <E>)", "not found", "", PAPER["T_Edw"]))
        rows.append(("Edwards: why T_Edw was not found", str(s.get("t_edw_note", "")), "", ""))
    pi = s.get("path_independence")
    if pi:
        rows.append(("Edwards: route 2 minus path 1, final E", num(value(pi)), num(value(pi, "error"), 1),
                     "0 (path independence)"))
        rows.append(("Edwards: path independence (|z| < 2)", f"{yes_no(pi.get('agree_2_sigma'))}, z = {float(pi['z']):.2f}",
                     "", "yes"))
    a, b = s.get("equilibration_energy_first_half"), s.get("equilibration_energy_second_half")
    if a and b:
        rows.append(("Edwards: E at A, first / second half of the equilibration", f"{num(value(a))} / {num(value(b))}",
                     f"{num(value(a, 'error'), 1)} / {num(value(b, 'error'), 1)}", "equal (equilibrated)"))
        rows.append(("Edwards: E_block at A / equipartition (3N/2) T_aux",
                     fix(s.get("equilibration_e_block_over_equipartition")), "", "1"))
    if "at_a" in s:
        rows.append(("Edwards: unbalanced grains at A / at B",
                     f"{fix(s['at_a']['unbalanced_fraction'])} / {fix(s['at_b']['unbalanced_fraction'])}", "", ""))
    return rows


def anneal_paths(s):
    """One row per path: where its final E falls against the shear E distribution."""
    out = []
    for a in (s or {}).get("paths", []):
        g = a["name"]
        nan = float("nan")
        out.append((g, str(a.get("description", "")), num(a.get("t_star_end")), num(a.get("energy_before_quench")),
                    num(a.get("energy")), f"{a.get('z_score') if a.get('z_score') is not None else nan:.2f}",
                    f"{a.get('percentile') if a.get('percentile') is not None else nan:.0f}", yes_no(a.get("blocked")),
                    f"{a.get('max_force_ratio') if a.get('max_force_ratio') is not None else nan:.2g}",
                    PATH_PAPER.get(g, "")))
    order = {k: n for n, k in enumerate(["path1", "path2", "path3", "route2", "path1_replica"])}
    return sorted(out, key=lambda row: (order.get(row[0], 2.5), row[0]))


PATH_HEAD = ["path", "route", "T* at the end", "E before the quench", "final E", "z vs shear E",
             "percentile of shear E", "blocked", "max |F_a| / mean f", "paper"]


def parameters(s):
    return ", ".join(f"{k} = {v}" for k, v in s.get("parameters", {}).items() if k != "species")


RATE_HEAD = ["rate (R1 units)", "rate (paper units)", "T_dyn large", "T_dyn small", "T_dyn large (paper units)",
             "T_dyn small (paper units)", "T_dyn(large) / T_dyn(small)", "T_kin,x large", "T_kin,x small",
             "T_kin,x large (paper units)", "T_kin,x small (paper units)", "pressure (MPa)", "origins", "status"]


def pm(q, digits=2):
    """value +- error of a {value, error} entry ("nan" for a missing one)."""
    v, e = value(q), value(q, "error")
    return f"{num(v, digits)} +- {num(e, 1)}" + unresolved(v, e) if v is not None else "nan"


def rate_rows(summary):
    """One row per rate of summary.json's rate_sweep, in the order of RATE_HEAD."""
    out = []
    for r in summary.get("rate_sweep") or []:
        td, tdp = r.get("t_dyn", {}), r.get("t_dyn_paper_units", {})
        tk, tkp = r.get("t_kin_x", {}), r.get("t_kin_x_paper_units", {})
        sr = r.get("species_ratio")
        out.append([num(r["rate"], 2), num(r["rate_paper_units"], 2), pm(td.get("large")), pm(td.get("small")),
                    pm(tdp.get("large")), pm(tdp.get("small")),
                    f"{fix(value(sr), 2)} +- {fix(value(sr, 'error'), 2)}" if sr else "",
                    pm(tk.get("large")), pm(tk.get("small")), num(value(tkp.get("large")), 2),
                    num(value(tkp.get("small")), 2), fix(value(r.get("pressure_during_shear_mpa")), 1),
                    str(r.get("origins")), str(r.get("status"))])
    return out


def rate_intro(summary):
    s = stage(summary, "rate_sweep")
    prm = s.get("parameters", {})
    forces = ", ".join(f"{float(f):.3g}" for f in str(prm.get("forces", "")).split()) or "?"
    text = (f"`edwards sweep --parameter rate` on the run's packing, frictionless, f = {forces} "
            f"(R1 units), {prm.get('trajectories', '?')} trajectories x {prm.get('origins', '?')} origins of "
            f"{prm.get('window_strain', '?')} strain per rate after a transient of {prm.get('transient_strain', '?')}, "
            "twin runs with the control variate. The paper's rate is 1e-4 in its units (5.8e-5 in R1 units); its "
            "claim: T_dyn approaches a rate-independent value as the rate falls while T_kin keeps falling "
            "(figure rate_sweep.png). Errors: T_dyn jackknife (over trajectories with 4 or more, else origins), "
            "T_kin batch means.")
    if summary.get("quick"):
        text += (" Quick run: a smoke test of the stage (windows of 0.05 strain, far too short for the B(chi) line "
                 "to form): its T_dyn is not a measurement, its T_kin is.")
    return text


STAGES = [("packing", "packing.h5"), ("packing_frictional", "packing_frictional.h5"), ("fdt_frictionless", "fdt_frictionless.h5"), ("fdt_frictional", "fdt_frictional.h5"),
          ("pooled", "pooled.h5"), ("anneal", "anneal.h5"), ("shear_frames", "shear_frames.h5"),
          ("population", "population.h5"), ("exchange", "exchange.h5"), ("rate_sweep", "rate_sweep/sweep.h5")]


def pooled_label(s):
    """The pooled stage's label: its packings, and the packings of every force that fewer of them ran
    (`edwards pool` pools each force over the runs that have it: the full run's first packings alone
    run 1e-4), e.g. "frictionless, 17 packings pooled (f = 0.0001: 4)"."""
    runs = (s.get("parameters") or {}).get("inputs", "independent")
    fewer = [f"f = {fr['force']:.2g}: {fr['runs']}" for fr in s.get("forces", [])
             if "runs" in fr and str(fr["runs"]) != str(runs)]
    return f"frictionless, {runs} packings pooled" + (f" ({', '.join(fewer)})" if fewer else "")


def pressure_rows(pk, name):
    """A packing's pressure: at rest, and under shear when its volume was found by the sheared servo."""
    if "sheared_pressure_mpa" not in pk:
        return [(f"{name}: pressure (MPa, glass)", f"{pk['pressure_mpa']:.2f}", "", PAPER["pressure"])]
    sp = pk["sheared_pressure_mpa"]
    return [(f"{name}: pressure at rest after the sheared servo (MPa)", f"{pk['pressure_mpa']:.2f}", "", ""),
            (f"{name}: pressure under shear at the volume kept (MPa)", f"{sp['value']:.2f}", f"{sp['error']:.2f}",
             PAPER["pressure"])]


def main(out):
    summary = load_summary(out)
    pk = stage(summary, "packing")
    rows = []
    if pk:
        rows.append(("packing: volume fraction", f"{pk['volume_fraction']:.4f}", "", "above 0.64"))
        rows += pressure_rows(pk, "packing")
        rows.append(("packing: coordination z / without rattlers",
                     f"{pk['coordination']:.2f} / {pk['coordination_no_rattlers']:.2f}", "", PAPER["z"]))
    fpk = stage(summary, "packing_frictional")
    if fpk:
        rows.append(("frictional packing (mu = 0.3, compressed with friction): volume fraction",
                     f"{fpk['volume_fraction']:.4f}", "", ""))
        rows += pressure_rows(fpk, "frictional packing")
        rows.append(("frictional packing: coordination z / without rattlers (fewer than 2 contacts)",
                     f"{fpk['coordination']:.2f} / {fpk['coordination_no_rattlers']:.2f}", "", ""))
    rows += fdt_rows(stage(summary, "fdt_frictionless"), "frictionless", PAPER["T_dyn_frictionless"])
    rows += fdt_rows(stage(summary, "fdt_frictional"), "frictional (mu = 0.3)", PAPER["T_dyn_frictional"])
    pooled = stage(summary, "pooled")
    if pooled:
        rows += fdt_rows(pooled, pooled_label(pooled), PAPER["T_dyn_frictionless"])
    rows += anneal_rows(stage(summary, "anneal"))
    paths = anneal_paths(stage(summary, "anneal"))
    rows += population_rows(out)
    rows += population_rows(out, "exchange")
    timings = {"stages": summary.get("timings", [])}

    figures = sorted(f for f in os.listdir(out) if f.endswith(".png"))

    md = ["# Makse & Kurchan (2002) reproduced by edwards", "",
          f"Code version {summary.get('code_version', '?')}, seed {summary.get('seed', '?')}, "
          f"{'quick' if summary.get('quick') else 'full'} run. Every number below was read from summary.json, "
          "which holds every stage's summary (the same numbers as the stage files' /results); errors are one standard error (jackknife over independent trajectories, or over time origins "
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
    md += population_sections(out, "exchange")
    rates = rate_rows(summary)
    if rates:
        md += ["", "## The quasi-static plateau: T_dyn and T_kin against the shear rate", "", rate_intro(summary), "",
               "| " + " | ".join(RATE_HEAD) + " |", "|" + " --- |" * len(RATE_HEAD)]
        md += ["| " + " | ".join(row) + " |" for row in rates]
    md += ["", "## Time per stage", "", "| stage | seconds |", "| --- | --- |"]
    md += [f"| {s['stage']} | {s['seconds']:.1f} |" for s in timings.get("stages", [])]
    md += ["", "## Parameters", ""]
    for name, f in STAGES:
        if stage(summary, name):
            md += [f"- `{f}`: {parameters(stage(summary, name))}"]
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
    h += population_html(out, "exchange")
    if rates:
        h += ["<h2>The quasi-static plateau: T_dyn and T_kin against the shear rate</h2>",
              f"<p>{html.escape(rate_intro(summary))}</p><table><tr>"
              + "".join(f"<th>{html.escape(c)}</th>" for c in RATE_HEAD) + "</tr>"]
        h += ["<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in rates]
        h += ["</table>"]
    h += ["<h2>Time per stage</h2><table>"]
    h += [f"<tr><td>{html.escape(s['stage'])}</td><td>{s['seconds']:.1f} s</td></tr>" for s in timings.get("stages", [])]
    h += ["</table><h2>Parameters</h2><ul>"]
    for name, f in STAGES:
        if stage(summary, name):
            h += [f"<li><code>{f}</code>: {html.escape(parameters(stage(summary, name)))}</li>"]
    h += ["</ul><h2>Figures</h2>"]
    for f in figures:
        data = base64.b64encode(open(os.path.join(out, f), "rb").read()).decode()
        h += [f"<h3>{f}</h3><img src='data:image/png;base64,{data}'>"]
    h += ["</body></html>"]
    open(os.path.join(out, "report.html"), "w").write("\n".join(h))
    print(f"report: {len(rows)} measured numbers, {len(figures)} figures")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")

"""Figures of `edwards anneal` (paper Fig. 3): run as scripts/python.sh scripts/plot_anneal.py anneal.h5.

Writes next to the file:
  <stem>_fig3.png  E against T_aux along the trunk and every path (log x, T_aux decreasing to the
                   right), with the band <E> +- sd of E during shear; E_block and the fraction of
                   unbalanced grains against T_aux.
  <stem>_scan.png  final E against the T* endpoint (paths and scan from B, route 2), the shear band,
                   T_dyn and T_Edw with its error.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def series(f, name):
    """A series from /observables (run time series) or /results/series (the others, e.g. shear_energy)."""
    g = f["observables"][name] if name in f.get("observables", {}) else f["results/series"][name]
    cols = [c.decode() if isinstance(c, bytes) else str(c) for c in g.attrs["columns"]]
    v = g["value"][()]
    if v.ndim == 1:
        v = v[:, None]
    out = {c: v[:, k] for k, c in enumerate(cols)}
    out["step"] = g["step"][()]
    return out


def attr(obj, name, default=None):
    if name not in obj.attrs:
        return default
    v = obj.attrs[name]
    return v.decode() if isinstance(v, bytes) else v


STYLE = {
    "trunk": dict(color="0.4", lw=1.5, label="A -> B"),
    "path1": dict(color="tab:red", lw=1.8, label="path 1: T* -> T_dyn"),
    "path2": dict(color="tab:blue", lw=1.8, label="path 2: T* -> T_dyn / f"),
    "path3": dict(color="tab:green", lw=1.8, label="path 3: T* held"),
    "route2": dict(color="tab:purple", lw=1.4, ls="--", label="route 2: A -> T_dyn"),
    "path1_replica": dict(color="tab:red", lw=1.0, ls=":", label="path 1, other noise"),
}


def main(path):
    stem = os.path.splitext(path)[0]
    with h5py.File(path, "r") as f:
        names = list(f["observables"].keys())
        runs = [n for n in names if n == "trunk" or n.startswith(("path", "scan", "route"))]
        data = {n: series(f, n) for n in runs}
        res = f["results"]
        e_mean, e_sd = attr(res, "energy_mean"), attr(res, "energy_sd")
        t_dyn = attr(res, "T_dyn")
        tol = attr(res, "blocked_tolerance", 1e-3)
        q_temp = attr(f["parameters"], "quench_temperature", -1.0)
        grains = f["particles/all/species"].shape[0]
        te = f["results/T_Edw"]
        t_edw, t_edw_err, found = attr(te, "T_Edw", 0.0), attr(te, "T_Edw_error", 0.0), attr(te, "found", 0)
        ends = {}
        for n in f["results/paths"].keys():
            g = f["results/paths"][n]
            ends[n] = (attr(g, "T_star_end"), attr(g, "E"), attr(g, "blocked"), attr(g, "from_branch_point"),
                       attr(g, "E_before_quench"))

    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    ax_e, ax_step, ax_b, ax_u = axes[0, 0], axes[0, 1], axes[1, 0], axes[1, 1]
    for n in runs:
        d = data[n]
        st = STYLE.get(n, dict(color="0.7", lw=0.8, label=None))
        # The quench (T* = T_aux = quench temperature) would be a vertical line at one T_aux: the
        # lines stop before it and a marker shows the quenched (blocked) E.
        anneal = ~((d["T_star"] == q_temp) & (d["T_aux"] == q_temp))
        for a, key in ((ax_e, "E"), (ax_b, "E_block"), (ax_u, "unbalanced_fraction")):
            a.plot(d["T_aux"][anneal], d[key][anneal], **st)
        if n != "trunk":
            ax_e.plot([d["T_aux"][anneal][-1]], [d["E"][-1]], "o", color=st["color"], ms=5)
        ax_step.plot(d["step"], d["E"], **st)
    for a in (ax_e, ax_b, ax_u):
        a.set_xscale("log")
        a.invert_xaxis()
        a.set_xlabel("T_aux")
    for a in (ax_e, ax_step):
        a.axhspan(e_mean - e_sd, e_mean + e_sd, color="orange", alpha=0.3, label="shear <E> +- sd")
        a.axhline(e_mean, color="orange")
        a.set_ylabel("E")
    ax_e.set_title("E along the anneal (Fig. 3); dots: after the quench")
    ax_e.legend(fontsize=7)
    ax_step.set_xlabel("sampler step")
    ax_step.set_title("E against step (every stage, quench included)")
    t_all = np.concatenate([data[n]["T_aux"] for n in runs])
    t_line = np.geomspace(t_all.min(), t_all.max(), 50)
    ax_b.plot(t_line, 1.5 * grains * t_line, "k:", lw=1, label="(3N/2) T_aux (equilibrium, harmonic)")
    ax_b.legend(fontsize=7)
    ax_b.set_yscale("log")
    ax_b.set_ylabel("E_block = sum |F_a|^2")
    ax_u.set_ylabel(f"fraction with |F_a| > {tol:g} <f>")
    fig.tight_layout()
    fig.savefig(stem + "_fig3.png", dpi=120)

    fig, a = plt.subplots(figsize=(6.5, 4.6))
    a.axhspan(e_mean - e_sd, e_mean + e_sd, color="orange", alpha=0.3, label="shear <E> +- sd")
    a.axhline(e_mean, color="orange")
    for n, (t, e, blocked, from_b, pre) in sorted(ends.items(), key=lambda kv: kv[1][0]):
        color = STYLE.get(n, {}).get("color", "k")
        marker = "o" if from_b else "s"
        a.plot([t], [e], marker, color=color, mfc=color if blocked else "none")
        a.plot([t], [pre], "x", color=color)
        a.annotate(n, (t, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
    a.plot([], [], "kx", label="before the quench (not blocked)")
    a.axvline(t_dyn, color="tab:red", ls=":", label="T_dyn")
    t_ends = [v[0] for v in ends.values()]
    if t_edw > 0 and min(t_ends) / 10 < t_edw < max(t_ends) * 10:
        a.axvspan(max(t_edw - t_edw_err, t_edw * 1e-3), t_edw + t_edw_err, color="gray", alpha=0.25,
                  label="T_Edw" + ("" if found else " (not significant or extrapolated)"))
    a.set_xscale("log")
    a.set_xlabel("T* endpoint")
    a.set_ylabel("final E (dots; open: not blocked), E before the quench (x)")
    a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(stem + "_scan.png", dpi=120)
    print(f"figures: {stem}_fig3.png {stem}_scan.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_anneal.py anneal.h5")
    main(sys.argv[1])

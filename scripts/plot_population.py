"""Figures of `edwards population`: run as scripts/python.sh scripts/plot_population.py population.h5.

Writes next to the file <stem>_fig3.png, two panels per start:
  left:  population annealing: mean E of the population against T_aux along the trunk and every
         branch (log x, T_aux decreasing to the right), with the population's spread (mean +- sd
         over replicas) and the band <E> +- sd during shear; replica exchange: <E> per level over
         the two halves of the measured sweeps, with the move, new-state and swap fractions;
  right: <E>_blocked(T*) after the quench (the curve, errors over families, the paper's paths),
         the other start's curve (faint), the shear band, T_dyn and T_Edw with its error.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def attr(obj, name, default=None):
    if name not in obj.attrs:
        return default
    v = obj.attrs[name]
    return v.decode() if isinstance(v, bytes) else v


def main(path):
    f = h5py.File(path, "r")
    res = f["results"]
    starts = [s for s in ("random", "shear") if s in res]
    if not starts:
        print(f"plot_population: {path} has no results")
        return
    e_shear = float(attr(res, "energy_shear", np.nan))
    t_dyn = float(attr(res, "T_dyn", np.nan))
    t_edw = float(attr(res, "T_Edw", np.nan)) if attr(res, "T_Edw_found", 0) else np.nan
    t_edw_err = float(attr(res, "T_Edw_error", np.nan))
    fig, axes = plt.subplots(len(starts), 2, figsize=(12, 4.5 * len(starts)), squeeze=False)
    for row, s in enumerate(starts):
        g = res[s]
        ax = axes[row][0]
        if "trace" in g and g["trace"].shape[0] > 0:
            tr = g["trace"][()]
            names = str(attr(g["trace"], "branches", "")).split(",")
            for b in np.unique(tr[:, 0]):
                m = tr[:, 0] == b
                label = "trunk" if b < 0 else (names[int(b)] if int(b) < len(names) else f"branch {int(b)}")
                line, = ax.plot(tr[m, 2], tr[m, 3], lw=1.5 if b < 0 else 1.0, label=label, color="k" if b < 0 else None)
                ax.fill_between(tr[m, 2], tr[m, 3] - tr[m, 4], tr[m, 3] + tr[m, 4], color=line.get_color(), alpha=0.15)
            ax.axhline(e_shear, color="r", ls="--", lw=1, label="<E> during shear")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.invert_xaxis()
            ax.set_xlabel("T_aux")
            ax.set_ylabel("E (population mean +- sd)")
            ax.set_title(f"{s} start: population along the schedule")
        elif f"exchange/{s}/levels" in res:
            plot_exchange_levels(ax, res[f"exchange/{s}/levels"], s)
        else:
            ax.set_axis_off()
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, ncol=2)
        ax = axes[row][1]
        pts = [(attr(g[n], "T_star"), attr(g[n], "E"), attr(g[n], "E_error"), n) for n in g if n.startswith(("curve", "path"))]
        curve = sorted(p for p in pts if p[3].startswith("curve"))
        if curve:
            t, e, err, _ = zip(*curve)
            ax.errorbar(t, e, yerr=np.nan_to_num(np.array(err, dtype=float)), fmt="o-", label="<E> blocked, curve")
        for other in starts:  # the other start's curve, faint: equal to this one in equilibrium
            if other == s:
                continue
            cv = sorted((attr(res[other][n], "T_star"), attr(res[other][n], "E"), attr(res[other][n], "E_error"))
                        for n in res[other] if n.startswith("curve"))
            if cv:
                t, e, err = zip(*cv)
                ax.errorbar(t, e, yerr=np.nan_to_num(np.array(err, dtype=float)), fmt=".--", color="grey", alpha=0.6,
                            label=f"{other} start's curve")
        for t, e, err, n in pts:
            if n.startswith("path"):
                ax.errorbar([t], [e], yerr=[np.nan_to_num(err)], fmt="s", label=n)
        ax.axhline(e_shear, color="r", ls="--", lw=1, label="<E> during shear")
        if "shear_inherent" in res:  # the blocked states the shear visits: the band to compare with
            inh = res["shear_inherent"]
            e_is, e_is_err = float(attr(inh, "E", np.nan)), float(attr(inh, "E_error", 0.0))
            if np.isfinite(e_is):
                ax.axhspan(e_is - np.nan_to_num(e_is_err), e_is + np.nan_to_num(e_is_err), color="r", alpha=0.15,
                           label="shear's inherent structures")
        if np.isfinite(t_dyn):
            ax.axvline(t_dyn, color="g", ls=":", label="T_dyn")
        if np.isfinite(t_edw):
            ax.axvspan(t_edw - np.nan_to_num(t_edw_err), t_edw + np.nan_to_num(t_edw_err), color="b", alpha=0.2,
                       label="T_Edw")
        ax.set_xscale("log")
        ax.set_xlabel("T*")
        ax.set_ylabel("<E> of the blocked states")
        ax.set_title(f"{s} start: E_blocked(T*)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    out = os.path.splitext(path)[0] + "_fig3.png"
    fig.savefig(out, dpi=110)
    print(f"plot_population: wrote {out}")
    plot_forces(path, res, starts, t_dyn)


def plot_exchange_levels(ax, levels, start):
    """Replica exchange, one start: <E> over the first and second halves of the measured sweeps per
    level (equal when the chain is stationary), and the move acceptance and new-state fraction."""
    cols = str(attr(levels, "columns", "")).split(",")
    m = levels[()]
    c = {name: i for i, name in enumerate(cols)}
    t = m[:, c["T_star"]]
    for half, style in (("first", "o-"), ("second", "s--")):
        ax.errorbar(t, m[:, c[f"E_{half}_half"]], yerr=np.nan_to_num(m[:, c[f"E_{half}_half_error"]]), fmt=style,
                    label=f"<E>, {half} half of the measured sweeps")
    ax.set_xscale("log")
    ax.set_xlabel("T*")
    ax.set_ylabel("<E> of the blocked states")
    ax.set_title(f"{start} start: stationarity and acceptance per level")
    rates = ax.twinx()
    for name, style in (("move_acceptance", "k:"), ("new_state_fraction", "m:"), ("swap_acceptance", "c:")):
        if name in c:
            rates.plot(t, m[:, c[name]], style, label=name.replace("_", " "))
    rates.set_ylim(0, 1)
    rates.set_ylabel("fraction")
    rates.legend(fontsize=6, loc="lower right")


def plot_forces(path, res, starts, t_dyn):
    """P(f / <f>) of the shear's inherent structures beside each start's curve point nearest T_dyn."""
    if "shear_inherent" not in res:
        return
    width = float(attr(res, "force_bin_width", 0.2))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    p = res["shear_inherent/force_distribution"][()].ravel()
    x = (np.arange(len(p)) + 0.5) * width
    ax.plot(x, p, "k-", lw=2, label=f"shear inherent structures (E {attr(res['shear_inherent'], 'E'):.3g})")
    for s in starts:
        g = res[s]
        curve = [n for n in g if n.startswith("curve")]
        if not curve or not np.isfinite(t_dyn):
            continue
        n = min(curve, key=lambda c: abs(np.log(attr(g[c], "T_star") / t_dyn)))
        if "force_distribution" in g[n]:
            ax.plot(x, g[n]["force_distribution"][()].ravel(), "o-",
                    label=f"{s} start, {n} (T* {attr(g[n], 'T_star'):.2g}, E {attr(g[n], 'E'):.3g})")
    ax.set_yscale("log")
    ax.set_xlabel("f / <f> (last bin: everything above)")
    ax.set_ylabel("P(f / <f>)")
    ax.set_title("contact forces of blocked states")
    ax.legend(fontsize=7)
    fig.tight_layout()
    out = os.path.splitext(path)[0] + "_forces.png"
    fig.savefig(out, dpi=110)
    print(f"plot_population: wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1])

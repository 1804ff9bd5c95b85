#!/usr/bin/env python3
"""Figures of an `edwards fdt` file, like Makse & Kurchan (2002) Figs. 1 and 2.

  <stem>_fig1.png  B_s(t) (mean-square displacement along x) and chi_s(t) (integrated response)
                   against the lag t - t_w, per species, one row per force amplitude f.
  <stem>_fig2.png  The parametric plot B_s against chi_s per species, one panel per force, with
                   the fitted line B = a + 2 T chi over the fit window and T_dyn in the legend.

Both are written next to the HDF5 file (fdt.h5 -> fdt_fig1.png, fdt_fig2.png) unless --out-dir
is given. Everything is read from the file (series <group>/<name>/{step,time,value} with a `columns`
attribute, in /observables when sampled along the run, in /results/series when a function of the lag; fits in f<j>_fdt_temperature_<species>; /results and /parameters).
Usage: scripts/python.sh scripts/plot_fdt.py FILE.h5 [--out-dir DIR] [--dpi N]
"""
import argparse
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

CURVE = re.compile(r"^f(\d+)_fdt_curve_(.+)$")


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def series(f, name):
    """One series as (time, {column: values}), or None when absent: run time series are in
    /observables, lag series and fits in /results/series (older files: all in /observables)."""
    path = next((p for p in (f"observables/{name}", f"results/series/{name}") if p in f), None)
    if path is None:
        return None
    g = f[path]
    value = np.asarray(g["value"][()], dtype=float)
    if value.ndim == 1:
        value = value[:, None]
    cols = [text(c) for c in np.atleast_1d(g.attrs.get("columns", [str(k) for k in range(value.shape[1])]))]
    return np.asarray(g["time"][()], dtype=float), {c: value[:, k] for k, c in enumerate(cols)}


def attrs(f, path):
    return {k: (text(v) if isinstance(v, (bytes, str)) else v) for k, v in f[path].attrs.items()} if path in f else {}


def load(path):
    """Per force j: amplitude, and per species the curve and the fit (None if not analysed)."""
    with h5py.File(path, "r") as f:
        params = attrs(f, "parameters")
        names = sorted(set().union(*(f[g].keys() for g in ("observables", "results/series") if g in f)))
        forces = {}
        for n in names:
            m = CURVE.match(n)
            if not m:
                continue
            j, sp = int(m.group(1)), m.group(2)
            if params.get("axes", "x") == "xz" and sp.endswith(("_x", "_z")):
                continue  # the figures show the headline, the fit to the mean of the two axes
            t, curve = series(f, n)
            fit_series = series(f, f"f{j}_fdt_temperature_{sp}")
            fit = {k: float(v[0]) for k, v in fit_series[1].items()} if fit_series else None
            entry = forces.setdefault(j, {"species": {}})
            entry["species"][sp] = {"t": t, "curve": curve, "fit": fit}
        # Runs too short for the analysis (fewer than two origins) still have the raw means.
        for n in names:
            m = re.match(r"^f(\d+)_msd$", n)
            if not m or int(m.group(1)) in forces:
                continue
            j = int(m.group(1))
            t, b = series(f, n)
            _, chi = series(f, f"f{j}_response")
            if series(f, f"f{j}_unperturbed_response"):
                _, chi0 = series(f, f"f{j}_unperturbed_response")
                chi = {k: chi[k] - chi0[k] for k in chi}
            forces[j] = {"species": {sp: {"t": t, "curve": {"msd": b[sp], "chi": chi[sp]}, "fit": None} for sp in b}}
        for j, entry in forces.items():
            entry["force"] = float(attrs(f, f"results/f{j}").get("force", params.get(f"force_{j}", np.nan)))
        kinetic = {sp: attrs(f, f"results/kinetic/{sp}") for sp in (f["results/kinetic"].keys() if "results/kinetic" in f else [])}
    if not forces:
        raise SystemExit(f"plot_fdt: {path} has no f<j>_fdt_curve_<species> or f<j>_msd series; is it an `edwards fdt` file?")
    return params, dict(sorted(forces.items())), kinetic


def band(ax, t, y, err, **kw):
    line = ax.plot(t, y, **kw)[0]
    if err is not None:
        ax.fill_between(t, y - err, y + err, color=line.get_color(), alpha=0.25, linewidth=0)
    return line


def positive_log(ax, values):
    """Log axes when every plotted value after the first (lag 0) is positive."""
    if all(np.all(v[1:] > 0) for v in values):
        ax.set_xscale("log")
        ax.set_yscale("log")


def mark_window(ax, fit, color):
    if fit and np.isfinite(fit.get("t_min", np.nan)):
        ax.axvspan(fit["t_min"], fit["t_max"], color=color, alpha=0.07, linewidth=0)


def strain_axis(ax, rate):
    if rate and rate > 0:
        sec = ax.secondary_xaxis("top", functions=(lambda t: t * rate, lambda s: s / rate))
        sec.set_xlabel(r"strain $\dot\gamma\,(t - t_w)$")


def axes_note(params):
    """What the curves are along: nothing for x (the paper's axis), else the axes' mean."""
    return ", x-z mean" if params.get("axes", "x") == "xz" else (", along z" if params.get("axes") == "z" else "")


def figure1(params, forces, out, dpi):
    rate = float(params.get("shear_rate", 0.0))
    fig, axes = plt.subplots(len(forces), 2, figsize=(10, 4.2 * len(forces)), squeeze=False)
    for row, (j, entry) in enumerate(forces.items()):
        ax_b, ax_c = axes[row]
        bs, cs = [], []
        for k, (sp, d) in enumerate(entry["species"].items()):
            color = f"C{k}"
            t, c = d["t"], d["curve"]
            band(ax_b, t, c["msd"], c.get("msd_error"), color=color, label=sp)
            band(ax_c, t, c["chi"], c.get("chi_error"), color=color, label=sp)
            mark_window(ax_b, d["fit"], color)
            mark_window(ax_c, d["fit"], color)
            bs.append(c["msd"])
            cs.append(c["chi"])
        positive_log(ax_b, bs)
        positive_log(ax_c, cs)
        title = f"f = {entry['force']:.3g}" + (" (twin runs)" if int(params.get("twin", 0)) else "") + axes_note(params)
        ax_b.set_title(f"mean-square displacement, {title}")
        ax_c.set_title(f"integrated response, {title}")
        ax_b.set_ylabel(r"$B_s(t, t_w) = \langle (x_i(t) - x_i(t_w))^2 \rangle_s$")
        ax_c.set_ylabel(r"$\chi_s(t, t_w) = \langle \epsilon_i (x_i(t) - x_i(t_w)) \rangle_s / f$")
        for ax in (ax_b, ax_c):
            ax.set_xlabel(r"$t - t_w$")
            ax.legend(title="species (shaded: fit window)", fontsize=8, title_fontsize=8)
            strain_axis(ax, rate)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)


def figure2(params, forces, kinetic, out, dpi):
    factor = float(params.get("einstein_factor", 2.0))
    fig, axes = plt.subplots(1, len(forces), figsize=(5.6 * len(forces), 4.8), squeeze=False)
    for ax, (j, entry) in zip(axes[0], forces.items()):
        for k, (sp, d) in enumerate(entry["species"].items()):
            color = f"C{k}"
            c, fit = d["curve"], d["fit"]
            chi, b = c["chi"], c["msd"]
            ax.errorbar(chi, b, xerr=c.get("chi_error"), yerr=c.get("msd_error"), fmt="o", ms=2.5, color=color,
                        elinewidth=0.6, alpha=0.6, errorevery=max(1, len(chi) // 12), label=f"{sp}: B vs chi")
            if not fit:
                continue
            inside = (d["t"] >= fit["t_min"]) & (d["t"] <= fit["t_max"])
            span = np.linspace(np.nanmin(chi), np.nanmax(chi), 50)
            ax.plot(span, fit["intercept"] + fit["slope"] * span, "--", color=color, linewidth=0.8)
            lo, hi = np.nanmin(chi[inside]), np.nanmax(chi[inside])
            seg = np.linspace(lo, hi, 20)
            ax.plot(seg, fit["intercept"] + fit["slope"] * seg, "-", color=color, linewidth=2.2,
                    label=rf"{sp}: $T_{{dyn}}$ = {fit['T_eff']:.3g} $\pm$ {fit['T_eff_error']:.2g}"
                          + ("" if fit.get("settled", 1) else " (not settled)"))
        ax.set_xlabel(r"$\chi_s(t, t_w)$")
        ax.set_ylabel(r"$B_s(t, t_w)$")
        ax.set_title(rf"f = {entry['force']:.3g}: $B = a + {factor:g}\,T_{{dyn}}\,\chi$ (thick: fit window)"
                     + axes_note(params))
        kin = ", ".join(f"{sp} {a['T_kin_x']:.2g}" for sp, a in kinetic.items() if "T_kin_x" in a)
        if kin:
            ax.text(0.98, 0.02, rf"$T_{{kin,x}}$: {kin}", transform=ax.transAxes, ha="right", va="bottom", fontsize=8)
        ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="HDF5 file written by `edwards fdt`")
    p.add_argument("--out-dir", help="where to write the PNGs (default: next to the file)")
    p.add_argument("--dpi", type=int, default=130)
    a = p.parse_args(argv)
    if not os.path.exists(a.file):
        raise SystemExit(f"plot_fdt: {a.file}: no such file")
    params, forces, kinetic = load(a.file)
    stem = os.path.splitext(os.path.basename(a.file))[0]
    out_dir = a.out_dir or os.path.dirname(os.path.abspath(a.file))
    os.makedirs(out_dir, exist_ok=True)
    fig1 = os.path.join(out_dir, f"{stem}_fig1.png")
    fig2 = os.path.join(out_dir, f"{stem}_fig2.png")
    figure1(params, forces, fig1, a.dpi)
    figure2(params, forces, kinetic, fig2, a.dpi)
    print(f"plot_fdt: wrote {fig1} and {fig2}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

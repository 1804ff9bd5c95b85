#!/usr/bin/env python3
"""Figure of an `edwards sweep` summary: temperatures against the swept parameter.

  <stem>.png  left:   T_dyn per species with its jackknife error bars (one marker per force when
                      several were used), against the swept parameter;
              middle: T_kin,x per species;
              right:  T_dyn / T_kin,x per species (the paper: about 100 for frictionless grains).

The x axis is logarithmic for rate, eta-n and pressure when every value is positive and they span
more than a factor 3; T_kin is on a log axis, T_dyn too unless a noisy point is not positive.
Points that failed (NaN) are left out. Everything comes from the file: /sweep/<column> datasets
and the /sweep attributes `parameter` and `columns` written by `edwards sweep`.
Usage: scripts/python.sh scripts/plot_sweep.py sweep.h5 [--out FILE.png] [--dpi N]
"""
import argparse
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {
    "rate": r"shear rate $\dot\gamma$ (units of $R_1^{-1} \sqrt{G/\rho}$)",
    "grains": "grains N",
    "eta-n": r"viscoelastic damping $\eta_n$",
    "pressure": "pressure (units of G)",
    "friction": r"friction $\mu$",
    "restitution": "coefficient of restitution e",
}
# T_dyn_<species>[_f<j>]; the T_dyn_paper_<species> columns (the same in the paper's units) are not
# species of their own.
T_DYN = re.compile(r"^T_dyn_(?!paper_)(.+?)(_f(\d+))?$")
PAPER_RATE = 1e-4  # the paper's shear rate, in its units (R_u = R1 + R2)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def load(path):
    with h5py.File(path, "r") as f:
        g = f["sweep"]
        parameter = text(g.attrs["parameter"])
        names = text(g.attrs["columns"]).split()
        cols = {n: np.asarray(g[n][()], dtype=float) for n in names}
        forces = text(f["parameters"].attrs.get("forces", "")).split() if "parameters" in f else []
    return parameter, cols, forces


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--out", help="output PNG (default: next to the file, same stem)")
    ap.add_argument("--dpi", type=int, default=120)
    a = ap.parse_args()
    parameter, cols, forces = load(a.file)
    x = cols["value"]
    order = np.argsort(x)
    xs = x[order]
    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(14, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    species = []
    for name in cols:
        m = T_DYN.match(name)
        if m and not name.endswith("_error") and m.group(1) not in species:
            species.append(m.group(1))
    markers = "osD^v"
    dyn_values = []
    for si, sp in enumerate(species):
        c = colors[si % len(colors)]
        kin = cols.get("T_kin_x_" + sp)
        dyn = sorted(n for n in cols if T_DYN.match(n) and T_DYN.match(n).group(1) == sp and not n.endswith("_error"))
        for fi, name in enumerate(dyn):
            m = T_DYN.match(name)
            j = int(m.group(3)) if m.group(3) else 0
            flabel = f", f = {forces[j]}" if len(dyn) > 1 and j < len(forces) else ""
            y, e = cols[name][order], cols.get(name + "_error", np.zeros_like(x))[order]
            dyn_values.append(y[np.isfinite(y)])
            mk = markers[fi % len(markers)] + "-"
            left.errorbar(xs, y, yerr=e, fmt=mk, color=c, capsize=3, label=rf"$T_{{dyn}}$ {sp}{flabel}")
            if kin is not None:
                right.errorbar(xs, y / kin[order], yerr=e / kin[order], fmt=mk, color=c, capsize=3,
                               label=rf"{sp}{flabel}")
        if kin is not None:
            kin_err = cols.get("T_kin_x_" + sp + "_error")
            middle.errorbar(xs, kin[order], yerr=None if kin_err is None else kin_err[order], fmt="x--", color=c,
                            capsize=3, label=rf"$T_{{kin,x}}$ {sp}")
    # A rate sweep marks the paper's rate (its 1e-4 in the toolkit's units, from the value_paper column).
    if parameter == "rate" and "value_paper" in cols and np.all(cols["value_paper"] > 0):
        paper_rate = PAPER_RATE * float(np.median(x / cols["value_paper"]))
        for ax in (left, middle, right):
            ax.axvline(paper_rate, color="0.4", ls=":", lw=1.2, label="the paper's rate")
        # The same rates in the paper's units on top of the middle panel.
        to_paper = float(np.median(cols["value_paper"] / x))
        top = middle.secondary_xaxis("top", functions=(lambda v: v * to_paper, lambda v: v / to_paper))
        top.set_xlabel("shear rate in the paper's units (R_u = R1 + R2)", fontsize=8)
    logx = parameter in ("rate", "eta-n", "pressure", "grains") and np.all(x > 0) and x.max() > 3 * x.min()
    for ax in (left, middle, right):
        if logx:
            ax.set_xscale("log")
            ax.set_xticks(xs)
            ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.3g"))
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel(LABELS.get(parameter, parameter))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    # Log temperatures unless a noisy point came out non-positive (then linear, with a zero line).
    dyn_all = np.concatenate(dyn_values) if dyn_values else np.array([])
    if dyn_all.size and np.all(dyn_all > 0):
        left.set_yscale("log")
    else:
        left.axhline(0.0, color="0.5", lw=0.8)
    middle.set_yscale("log")
    left.set_ylabel(r"$T_{dyn}$ (units of G R$^3$)")
    middle.set_ylabel(r"$T_{kin,x}$ (units of G R$^3$)")
    right.set_ylabel(r"$T_{dyn} / T_{kin,x}$")
    left.set_title("Einstein temperature (jackknife errors)", fontsize=10)
    middle.set_title("kinetic temperature", fontsize=10)
    right.set_title("ratio (the paper: about 100, frictionless)", fontsize=10)
    fig.suptitle(f"edwards sweep over {parameter}")
    fig.tight_layout()
    out = a.out or os.path.splitext(a.file)[0] + ".png"
    fig.savefig(out, dpi=a.dpi)
    print(f"written {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

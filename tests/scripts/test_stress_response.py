"""stress_response.py on synthetic `population --exchange-stress-field` outputs whose answer is exact.

Samples of tau drawn from N(mu, s^2) at field h_a: the same distribution tilted by exp(dh tau) is
N(mu + s^2 dh, s^2), so d<tau>/dh = Var(tau) holds exactly and the script's z must be small; a
second run B tilted by half as much (as if the field were half what it says) must give a large |z|. The files carry
what the script reads: the parameters' field and replicas, the cell, and per start the curve's
levels with their rows (E in column 0, sigma_yz in column 12, tau = -sigma_yz V).

Usage: test_stress_response.py SCRIPT SCRATCH_DIR (exit 77: h5py or numpy missing).
"""
import json
import os
import subprocess
import sys

try:
    import h5py
    import numpy as np
except ImportError:
    sys.exit(77)

LADDERS, SWEEPS, LENGTH = 16, 100, 2.0
VOLUME = LENGTH ** 3


def write_run(path, h, levels, rng):
    """levels: per level (T*, tau mean, tau sd); rows ladder-major per sweep as the program writes them."""
    with h5py.File(path, "w") as f:
        f.create_group("parameters").attrs.update({"exchange_stress_field": h, "replicas": LADDERS})
        f.create_dataset("particles/all/box/lees_edwards/value", data=np.array([[LENGTH, 0.0]]))
        for k, (t, mean, sd) in enumerate(levels, start=1):
            rows = np.zeros((LADDERS * SWEEPS, 16))
            tau = rng.normal(mean, sd, size=LADDERS * SWEEPS)
            rows[:, 0] = 1e-3 + 1e-4 * rng.standard_normal(LADDERS * SWEEPS)
            rows[:, 12] = -tau / VOLUME
            g = f.create_group(f"results/random/curve{k}")
            g.attrs["T_star"] = t
            g.create_dataset("samples", data=rows)


def run(script, a, b, out):
    subprocess.run([sys.executable, script, a, b, "--json", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


def main():
    script, scratch = sys.argv[1], sys.argv[2]
    os.makedirs(scratch, exist_ok=True)
    rng = np.random.default_rng(1)
    h_a, h_b = 0.0, 150.0
    base = [(1e-4, 0.0, 0.012), (1e-3, 0.002, 0.010), (1e-2, -0.001, 0.015)]
    tilted = [(t, m + s * s * (h_b - h_a), s) for t, m, s in base]
    wrong = [(t, m + 0.5 * s * s * (h_b - h_a), s) for t, m, s in base]
    paths = {name: os.path.join(scratch, f"{name}.h5") for name in ("a", "tilted", "wrong")}
    write_run(paths["a"], h_a, base, rng)
    write_run(paths["tilted"], h_b, tilted, rng)
    write_run(paths["wrong"], h_b, wrong, rng)
    good = run(script, paths["a"], paths["tilted"], os.path.join(scratch, "good.json"))
    bad = run(script, paths["a"], paths["wrong"], os.path.join(scratch, "bad.json"))
    failures = []
    for row, (t, m, s) in zip(good["starts"]["random"], base):
        if abs(row["predicted"] - s * s * (h_b - h_a)) > 4 * row["predicted_error"]:
            failures.append(f"T* {t}: predicted change {row['predicted']:.4g}, exact {s * s * (h_b - h_a):.4g}")
        if not (abs(row["z"]) < 3.5 and row["predicted_error"] > 0):
            failures.append(f"T* {t}: the exact tilt gives z = {row['z']:.2f}")
    for row in bad["starts"]["random"]:
        if not abs(row["z"]) > 5:
            failures.append(f"T* {row['t_star']}: half the tilt gives only z = {row['z']:.2f}")
    # The same ladder is required, and two equal fields refused.
    same = subprocess.run([sys.executable, script, paths["a"], paths["a"]], capture_output=True, text=True)
    if same.returncode == 0 or "two different stress fields" not in same.stderr:
        failures.append("two runs at the same field were not refused")
    print("\n".join(failures) if failures else "stress_response: exact tilt passes, a wrong one fails")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

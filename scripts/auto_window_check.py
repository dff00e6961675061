#!/usr/bin/env python3
"""`algobs estimate --window auto` against the best fixed window chosen on the truth.

Three noisy logs integrated by scipy (`compare_pynumdiff.simulate`: DOP853, sign friction by
events; independent of algobs):
  (a) the paper's open loop: A 61.14, B 15.14, mu 2, V = 0.8 + phi(t), theta(0) = 100, 2 s at
      1 kHz, noise 1e-3 (one direction: the friction is a constant);
  (b) another motor: A 23.7, B 4.3, mu 1, the same input, 3 s at 2 kHz, noise 5e-4;
  (c) reversals: the paper's motor, V = 0.9 sin(2 pi 0.5 t) from rest, 6 s at 1 kHz, noise
      1e-3, algobs given `--mu 2`.
For each, causal and two-sided: the velocity RMS over t >= 0.3 s of `--window auto` (the model
given), of every fixed window on the grid 0.02 * 2^(k/4) up to 2 s (the causal ones growing
from `--startup 0.05`, as auto's do), the best of those on the truth, and `--identify --window
auto` (no model given, no --mu). A row without an estimate from 0.3 s on is reported.

Usage: auto_window_check.py [--algobs target/release/algobs]   (numpy and scipy needed)
"""

import argparse
import csv
import io
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_pynumdiff import bezier, simulate  # noqa: E402

FROM = 0.3


def write_log(path, t, theta, inp, noise, seed):
    rng = np.random.default_rng(seed)
    y = theta + noise * rng.standard_normal(len(t))
    with open(path, "w") as f:
        f.write("t,position,input\n")
        for k in range(len(t)):
            f.write(f"{float(t[k])!r},{float(y[k])!r},{float(inp(t[k]))!r}\n")


def logs(tmp):
    vin = lambda t: 0.8 + 1.0 * bezier(t)  # noqa: E731
    vs = lambda t: 0.9 * np.sin(2 * np.pi * 0.5 * t)  # noqa: E731
    out = []
    for name, (a, b, mu, v, dur, rate, th0, noise, seed, model) in {
        "paper open loop": (61.14, 15.14, 2.0, vin, 2.0, 1000.0, 100.0, 1e-3, 1, "--a 61.14 --b 15.14"),
        "A 23.7, B 4.3, 2 kHz": (23.7, 4.3, 1.0, vin, 3.0, 2000.0, 100.0, 5e-4, 2, "--a 23.7 --b 4.3"),
        "reversals, --mu 2": (61.14, 15.14, 2.0, vs, 6.0, 1000.0, 0.0, 1e-3, 3, "--a 61.14 --b 15.14 --mu 2"),
    }.items():
        t, theta, omega, _ = simulate(a, b, mu, v, dur, rate, th0, 0.0)
        path = os.path.join(tmp, f"{seed}.csv")
        write_log(path, t, theta, v, noise, seed)
        out.append((name, path, t, omega, model.split()))
    return out


def run(algobs, path, args):
    p = subprocess.run([algobs, "estimate", "--input", path, *args], capture_output=True, text=True)
    if p.returncode:
        raise SystemExit(f"algobs {' '.join(args)}: {p.stderr}")
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    v = np.array([float(r["velocity"]) if r["velocity"] else np.nan for r in rows])
    chosen = [line for line in p.stderr.splitlines() if line.startswith("window auto:")]
    window = float(chosen[0].split()[2]) if chosen else None
    return v, window


def rms(t, v, truth):
    m = t >= FROM - 1e-9
    e = v[m] - truth[m]
    missing = int(np.isnan(e).sum())
    return float(np.sqrt(np.nanmean(e**2))), missing


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--algobs", default="target/release/algobs")
    args = ap.parse_args()
    grid = [0.02 * 2 ** (k / 4) for k in range(40) if 0.02 * 2 ** (k / 4) <= 2.0 + 1e-9]
    print("| log | mode | auto (window) | truth-best fixed (window) | ratio | no model: --identify, auto |")
    print("| --- | --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        for name, path, t, omega, model in logs(tmp):
            for mode, extra in (("causal", ["--startup", "0.05"]), ("two-sided", ["--two-sided"])):
                side = [] if mode == "causal" else ["--two-sided"]
                v, w_auto = run(args.algobs, path, model + ["--window", "auto", *side])
                auto, miss = rms(t, v, omega)
                fixed = []
                for w in grid:
                    fv, _ = run(args.algobs, path, model + ["--window", repr(w), *extra])
                    r, m = rms(t, fv, omega)
                    if m == 0:
                        fixed.append((r, w))
                best, w_best = min(fixed)
                nv, w_id = run(args.algobs, path, ["--identify", "--window", "auto", *side])
                no_model, miss_id = rms(t, nv, omega)
                note = "" if miss + miss_id == 0 else f" ({miss + miss_id} rows missing)"
                print(
                    f"| {name} | {mode} | {auto:.3e} ({w_auto:.3g} s) | {best:.3e} ({w_best:.3g} s) "
                    f"| {auto / best:.2f} | {no_model:.3e} ({w_id:.3g} s){note} |"
                )
                sys.stdout.flush()


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""EMPS: how well each model explains the raw measured force.

Protocol: the residual `gtau*vir - (M a + Fv v + Fc sign(v) + F0)` at every
sample from 1 s after the start to 1 s before the end, its relative 2-norm
`||r|| / ||gtau*vir||`, the force raw (not filtered).

 (i)  algobs: the physical parameters of `algobs identify --gain 35.15065188248547` on the
      file, the states (velocity, acceleration) of `algobs estimate` (causal, and
      `--two-sided` over a grid of windows), with A = gtau/M, B = Fv/M and the switch model's
      `--mu Fc/M` from that identification;
 (ii) the published IDIM-LS parameters with the benchmark's offline states: a 4th-order
      100 Hz Butterworth run forward and backward (scipy.signal.filtfilt) on qm, then
      numpy.gradient twice.

The held-input question. `--input-model hold` says row k's input is output at t_k and held
over [t_k, t_(k+1)); the pipeline then gives sample k row k-1's input, and the acceleration it
reports at t_k is the one just *before* t_k (under row k-1's input). The benchmark's
description (EMPS_Description.pdf, sec. 2.2) says vir(k) is computed at time k from qm(k)
and qm(k-1) (the control law with qdot(k) = (qfm(k) - qfm(k-1))/dt, qfm(k) = (qm(k) +
qm(k-1))/2) and is "directly measured by the dSPACE card". This script checks (1) which
samples vir(k) is computed from, by refitting the control law; (2) which input timing the
motion supports: the states and identification with the input column shifted by -1, 0, +1
rows (a copy of the log in a temp dir), under both input models, and the residual paired
with the force of the row whose input the reported acceleration is under.

Usage: emps_force_residual.py [--algobs target/release/algobs] [--data ../shared/data/emps]
"""

import argparse
import io
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.io
from scipy.signal import butter, filtfilt

GTAU = 35.15065188248547
PUBLISHED = dict(inertia=95.1089, viscous=203.5034, coulomb=20.3935, offset=-3.1648)
SKIP = 1.0
WINDOWS = (0.01, 0.015, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3)
run_std_last = run_dist_last = None


def load(data):
    m = scipy.io.loadmat(os.path.join(data, "DATA_EMPS.mat"))
    g = {k: np.asarray(m[k]).ravel() for k in ("t", "qm", "qg", "vir")}
    for k in ("gtau", "kp", "kv"):
        g[k] = float(np.asarray(m[k]).ravel()[0])
    return g


def mask(t):
    return (t >= t[0] + SKIP) & (t <= t[-1] - SKIP)


def rel(force, model, m):
    r = force[m] - model[m]
    return float(np.linalg.norm(r) / np.linalg.norm(force[m]))


def model_force(p, v, a):
    return p["inertia"] * a + p["viscous"] * v + p["coulomb"] * np.sign(v) + p["offset"]


def published_states(d):
    dt = float(np.mean(np.diff(d["t"])))
    b, a = butter(4, 100.0 / (0.5 / dt))
    qf = filtfilt(b, a, d["qm"])
    v = np.gradient(qf, dt)
    return v, np.gradient(v, dt)


def write_csv(path, t, q, u):
    with open(path, "w") as f:
        f.write("t,qm,vir\n")
        for a, b, c in zip(t, q, u):
            f.write(f"{float(a)!r},{float(b)!r},{float(c)!r}\n")


def run(exe, args):
    r = subprocess.run([exe] + args, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"algobs {' '.join(args)}: {r.stderr.strip()}")
    return r.stdout


def identify(exe, path, model):
    out = run(exe, ["identify", "--input", path, "--time-col", "t", "--position-col", "qm",
                    "--input-col", "vir", "--input-model", model, "--gain", repr(GTAU),
                    "--json"])
    j = json.loads(out)
    return j["physical"], j


def estimate(exe, path, p, model, window=None, two_sided=False, extra=()):
    args = ["estimate", "--input", path, "--time-col", "t", "--position-col", "qm",
            "--input-col", "vir", "--input-model", model,
            "--a", repr(GTAU / p["inertia"]), "--b", repr(p["viscous"] / p["inertia"]),
            "--mu", repr(p["coulomb"] / p["inertia"])]
    if window is not None:
        args += ["--window", repr(float(window))]
    if two_sided:
        args += ["--two-sided"]
    args += list(extra)
    d = np.genfromtxt(io.StringIO(run(exe, args)), delimiter=",", names=True)
    global run_std_last, run_dist_last
    run_std_last = d["velocity_std"] if "velocity_std" in d.dtype.names else None
    run_dist_last = d["disturbance"]
    return d["velocity"], d["acceleration"], args


def estimate_identify(exe, path, model, extra=()):
    """`estimate --identify` (its own identification)."""
    args = ["estimate", "--input", path, "--time-col", "t", "--position-col", "qm",
            "--input-col", "vir", "--input-model", model, "--identify"] + list(extra)
    d = np.genfromtxt(io.StringIO(run(exe, args)), delimiter=",", names=True)
    return d["velocity"], d["acceleration"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--algobs", default="target/release/algobs")
    ap.add_argument("--data", default="../shared/data/emps")
    ap.add_argument("--out", default="target/emps_force_residual.md")
    args = ap.parse_args()
    exe = args.algobs
    d = load(args.data)
    t, qm, vir = d["t"], d["qm"], d["vir"]
    assert abs(d["gtau"] - GTAU) < 1e-12
    force = GTAU * vir
    m = mask(t)
    md = io.StringIO()
    w = lambda s="": (md.write(s + "\n"), print(s))

    # (ii) the published parameters, the benchmark's offline states
    vp, ap_ = published_states(d)
    pub = rel(force, model_force(PUBLISHED, vp, ap_), m)
    w(f"EMPS force residual, relative 2-norm of gtau*vir - (M a + Fv v + Fc sign(v) + F0) on "
      f"[{t[0] + SKIP:.2f}, {t[-1] - SKIP:.2f}] s ({int(m.sum())} samples), raw force.\n")
    w(f"(ii) published parameters, Butterworth 4th order 100 Hz filtfilt + numpy.gradient "
      f"twice: **{100 * pub:.3f} %**\n")

    # (i) algobs
    phys, _ = identify(exe, os.path.join(args.data, "DATA_EMPS.mat"), "smooth")
    physh, _ = identify(exe, os.path.join(args.data, "DATA_EMPS.mat"), "hold")
    w("algobs identify --gain (physical): smooth " + ", ".join(
        f"{k} {v:.4f}" for k, v in sorted(phys.items())) + "; hold " + ", ".join(
        f"{k} {v:.4f}" for k, v in sorted(physh.items())) + "\n")
    path = os.path.join(args.data, "DATA_EMPS.mat")
    force_prev = np.concatenate([[force[0]], force[:-1]])  # row k-1's force at row k
    rows = []
    v, a = estimate_identify(exe, path, "smooth")
    rows.append(("causal `estimate --identify`", "smooth", "0.1", v, a, phys,
                 None))
    v, a = estimate_identify(exe, path, "hold")
    rows.append(("causal `estimate --identify`", "hold", "0.1", v, a, physh,
                 None))
    v, a = estimate_identify(exe, path, "smooth", ["--two-sided", "--window", "0.05"])
    rows.append(("`estimate --two-sided --identify`", "smooth", "0.05", v, a, phys, None))
    v, a, _ = estimate(exe, path, phys, "smooth", None, two_sided=True)
    rows.append(("`--two-sided`, no `--window` (auto)", "smooth", "auto", v, a, phys, None))
    for model, p in (("smooth", phys), ("hold", physh)):
        for win in WINDOWS:
            v, a, _ = estimate(exe, path, p, model, win, two_sided=True, extra=["--std"])
            std = run_std_last
            rows.append(("`--two-sided`", model, str(win), v, a, p, std))
    w("(i) algobs' identified parameters (its own input model) with algobs' states. Residual "
      "paired as the protocol says (force of row k with the estimate at row k), and paired with "
      "row k-1's force (the row whose input the hold model's acceleration at t_k is under, "
      "algobs::InputModel's documented convention). Last column: RMS of the two-sided "
      "`velocity_std` (m/s) on the same samples (the window's Cramer-Rao factor times its "
      "position-fit residual; needs no force).\n")
    w("| states | input model | window (s) | residual, force(k) | residual, force(k-1) | "
      "RMS velocity_std |\n|---|---|---|---|---|---|")
    best = None
    pick = None
    for name, model, win, v, a, p, std in rows:
        mf = model_force(p, v, a)
        e0, e1 = rel(force, mf, m), rel(force_prev, mf, m)
        sd = float(np.sqrt(np.mean(std[m] ** 2))) if std is not None else None
        w(f"| {name} | {model} | {win} | {100 * e0:.3f} % | {100 * e1:.3f} % | "
          f"{'' if sd is None else f'{sd:.3e}'} |")
        if std is not None and model == "smooth":
            if best is None or e0 < best[1]:
                best = (float(win), e0)
            if pick is None or sd < pick[2]:
                pick = (float(win), e0, sd)
    w(f"\n(i) `--two-sided`, smooth input (the default), identified parameters: window "
      f"{pick[0]} s (the smallest RMS velocity_std, chosen without the force) "
      f"**{100 * pick[1]:.3f} %**; best over the grid (chosen on the force) window {best[0]} s "
      f"**{100 * best[1]:.3f} %**; against (ii) **{100 * pub:.3f} %**. (i) < (ii): "
      f"**{'holds' if pick[1] < pub else 'does not hold'}** with the force-free choice, "
      f"**{'holds' if best[1] < pub else 'does not hold'}** with the best window.\n")

    # What the residual measures for a model-based acceleration.
    v, a, _ = estimate(exe, path, phys, "smooth", pick[0], two_sided=True)
    dist = run_dist_last
    r = force - model_force(phys, v, a)
    friction_gap = phys["inertia"] * dist - (phys["coulomb"] * np.sign(v) + phys["offset"])
    w("What it measures: algobs' acceleration is the model's, `a = A u - B v - Gamma^` "
      "(`Gamma^` the window's disturbance estimate), so with A = gtau/M and B = Fv/M the "
      "residual is `gtau (vir(k) - u_k) + M Gamma^_k - Fc sign(v_k) - F0`: the input cancels "
      "when `u_k = vir(k)` (smooth), and what is left is the disturbance estimate's departure "
      "from the identified friction. Checked at the pick: ||r - (M Gamma^ - Fc sign v - F0)|| / "
      f"||r|| = {np.linalg.norm((r - friction_gap)[m]) / np.linalg.norm(r[m]):.2e}. With "
      "`--input-model hold` `u_k = vir(k-1)`, so the residual paired with force(k) also carries "
      "`gtau (vir(k) - vir(k-1))`, the controller output's one-step change "
      f"(relative norm {rel(force, force_prev, m) * 100:.3f} % of the force on its own). The "
      "published pipeline's acceleration is the filtered position's second difference: its "
      "residual carries everything in the force above the filter's band.\n")

    # The held-input convention.
    w("### The held-input convention\n")
    # (1) which samples the logged vir(k) is computed from
    kp, kv, qg = d["kp"], d["kv"], d["qg"]
    dt = float(np.mean(np.diff(t)))
    qf = 0.5 * (qm + np.roll(qm, 1))
    qdot = (qf - np.roll(qf, 1)) / dt
    law = kp * kv * (qg - qm) - kv * qdot
    k = np.arange(3, len(t) - 3)
    for sft in (-1, 0, 1):
        res = vir[k + sft] - law[k]
        w(f"- the control law `kp kv (qg(k) - qm(k)) - kv (qfm(k) - qfm(k-1))/dt` against "
          f"vir(k{sft:+d}): RMS difference {np.sqrt(np.mean(res**2)):.3e} V "
          f"(vir RMS {np.sqrt(np.mean(vir**2)):.3f} V)")
    w("\nso row k's vir is computed from qm(k) (and qm(k-1), qm(k-2)): the output of the "
      "period that starts at t_k, held until t_(k+1), which is `--input-model hold`'s "
      "convention. Which timing does the motion support? The input column shifted by s rows "
      "(row k gets vir(k+s), the ends repeated; a copy in a temp dir), re-identified, then "
      "`--two-sided --std` on that identification: the RMS `velocity_std` is the window's "
      "Cramer-Rao factor (the same for every shift) times the position-fit residual, so the "
      "smallest is the input timing under which the model fits the measured position best. "
      "(smooth at shift s is roughly hold at s + 1/2: its linear interpolation averages "
      "vir(k) and vir(k+1) over [t_k, t_(k+1)).)\n")
    w("| shift s | input model | identify M, Fv, Fc, F0 | identify rel. residual | RMS "
      "velocity_std, window 0.02 / 0.05 / 0.1 | force residual (two-sided 0.05): force(k) "
      "[force(k-1)] | causal |\n|---|---|---|---|---|---|---|")
    tmp = tempfile.mkdtemp(prefix="emps_shift_")
    for sft in (-2, -1, 0, 1, 2):
        u = np.roll(vir, -sft)
        if sft > 0:
            u[-sft:] = vir[-1]
        elif sft < 0:
            u[:-sft] = vir[0]
        p_ = os.path.join(tmp, f"emps_shift{sft:+d}.csv")
        write_csv(p_, t, qm, u)
        for model in ("smooth", "hold"):
            ph, j = identify(exe, p_, model)
            sds = []
            for win in (0.02, 0.05, 0.1):
                v, a, _ = estimate(exe, p_, ph, model, win, two_sided=True, extra=["--std"])
                sds.append(float(np.sqrt(np.mean(run_std_last[m] ** 2))))
                if win == 0.05:
                    mf = model_force(ph, v, a)
                    two = f"{100 * rel(force, mf, m):.3f} % [{100 * rel(force_prev, mf, m):.3f} %]"
            v, a = estimate_identify(exe, p_, model)
            mf = model_force(ph, v, a)
            causal = f"{100 * rel(force, mf, m):.3f} % [{100 * rel(force_prev, mf, m):.3f} %]"
            w(f"| {sft:+d} | {model} | {ph['inertia']:.2f}, {ph['viscous']:.1f}, "
              f"{ph['coulomb']:.2f}, {ph['offset']:.2f} | {j['relative_residual']:.4f} | "
              + " / ".join(f"{x:.3e}" for x in sds) + f" | {two} | {causal} |")
    w()
    with open(args.out, "w") as f:
        f.write(md.getvalue())


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""`algobs estimate --two-sided` against PyNumDiff and scipy's Savitzky-Golay on noisy logs.

The claim checked: the velocity RMS of `--two-sided` (t >= 0.3 s) is at most half
of PyNumDiff's best truth-tuned method on the same logs:

  (a) the paper's open loop: A = 61.14, B = 15.14, mu = 2, V = 0.8 + phi(t) (the ERRATA Bezier
      over [0, 1] s), theta(0) = 100, theta'(0) = 0, 2 s at 1 kHz, position noise 1e-3;
  (b) a sine input with reversals: the same motor, V = 0.9 sin(2 pi 0.5 t), from rest, 4 s at
      1 kHz, noise 1e-3, algobs given `--mu 2`;
  (c) a 2 kHz motor: A = 23.7, B = 4.3, mu = 1, the paper's input and initial state, 2 s at
      2 kHz, noise 5e-4.

The logs are integrated here, independently of algobs: scipy's solve_ivp (DOP853, rtol 1e-10,
atol 1e-12), with the sign friction handled exactly by events, not smoothed: each segment of
constant direction is integrated with `mu sign` fixed and stops where the velocity crosses 0;
there the motor sticks if `|A V| <= mu` (until an event on `|A V| - mu`) or goes on the other
way. The amplifier's +-10 V limit of algobs' simulator is never reached by these inputs.

Every PyNumDiff method is tuned on the truth with PyNumDiff's own optimizer
(`pynumdiff.optimize`, its default search space and Nelder-Mead restarts) on exactly the metric
reported: the velocity RMS for t >= 0.3 s. (`optimize`'s own `padding` cuts both ends; so the
method is wrapped to return the truth before 0.3 s, which makes the optimizer's RMSE a fixed
monotone function of the reported one, sqrt(n_eval/n) times it.) scipy.signal.savgol_filter
(deriv=1) is tuned on a grid of odd windows and orders 2-5. algobs is not tuned on the truth:
its window is the one that minimises the mean of its own `velocity_std` column (the window's
Cramer-Rao bound times each window's residual noise estimate), from a grid; the table also
shows the truth-optimal grid window for reference. algobs is given the true model (A, B, and
mu for (b)), PyNumDiff none: the exact model is what algobs is for, and the table says what it
is worth with two more rows: the same rule with A and B both 1 % high, and `--identify` (the
model from the log itself; the 2 s logs are too short for `identify`, which says so).

Usage: compare_pynumdiff.py [--algobs target/release/algobs] [--out target/compare_pynumdiff.md]
       [--quick] (fewer PyNumDiff methods, for a smoke test) [--only abc] [--fresh]
The PyNumDiff tuning takes about two hours on 2 cores (tvrdiff and smooth_acceleration,
cvxpy per call); its results are cached in target/compare_pynumdiff_cache.json.
"""

import argparse
import io
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.signal import savgol_filter

FROM = 0.3  # errors from this time on (s)
# algobs' windows (s; up to twice the log's length, the longest --two-sided accepts)
WINDOWS = [0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0]


# ---------------------------------------------------------------------------------------------
# Simulation (independent of algobs)


def bezier(p):
    """The ERRATA rest-to-rest polynomial phi(p) on p clamped to [0, 1]."""
    p = np.clip(p, 0.0, 1.0)
    return p**5 * (252 - 1050 * p + 1800 * p**2 - 1575 * p**3 + 700 * p**4 - 126 * p**5)


def simulate(a, b, mu, vin, duration, rate, theta0, omega0):
    """theta'' + b theta' + mu sign(theta') = a V(t), sticking at rest while |a V| <= mu.

    Returns (t, theta, omega, alpha) on the grid k / rate, k = 0 .. duration * rate.
    """
    n = int(round(duration * rate)) + 1
    t = np.arange(n) / rate
    theta = np.empty(n)
    omega = np.empty(n)
    alpha = np.empty(n)
    t0, x = 0.0, np.array([theta0, omega0], dtype=float)

    def direction_at_rest(tt):
        f = a * vin(tt)
        return 0.0 if abs(f) <= mu else np.sign(f)

    s = np.sign(omega0) if omega0 != 0 else direction_at_rest(0.0)
    done = 0  # grid samples filled
    while done < n:
        if s == 0.0:  # stuck: wait until |a V| > mu
            ev = lambda tt, xx: abs(a * vin(tt)) - mu
            ev.terminal, ev.direction = True, 1
            sol = solve_ivp(lambda tt, xx: [0.0, 0.0], (t0, t[-1]), x, events=ev,
                            rtol=1e-10, atol=1e-12, max_step=1e-3)
            t1 = sol.t_events[0][0] if sol.t_events[0].size else t[-1] + 1.0
            while done < n and t[done] < t1:
                theta[done], omega[done], alpha[done] = x[0], 0.0, 0.0
                done += 1
            t0 = t1
            s = np.sign(a * vin(t1 + 1e-12))
            continue
        rhs = lambda tt, xx, s=s: [xx[1], a * vin(tt) - b * xx[1] - mu * s]
        ev = lambda tt, xx, s=s: xx[1] if tt > t0 else s  # the crossing of 0 (not the start)
        ev.terminal, ev.direction = True, -s
        sol = solve_ivp(rhs, (t0, t[-1]), x, method="DOP853", events=ev, dense_output=True,
                        rtol=1e-10, atol=1e-12, max_step=1e-2)
        t1 = sol.t_events[0][0] if sol.t_events[0].size else np.inf
        while done < n and t[done] <= min(t1, t[-1]) and not (t[done] == t1 and t1 < t[-1]):
            y = sol.sol(t[done]) if t[done] > t0 else x
            theta[done], omega[done] = y[0], y[1]
            alpha[done] = a * vin(t[done]) - b * y[1] - mu * s
            done += 1
        if not np.isfinite(t1):
            break
        x = np.array([sol.y_events[0][0][0], 0.0])
        t0 = t1
        if abs(a * vin(t1)) <= mu:
            s = 0.0
        else:
            s = np.sign(a * vin(t1))
    return t, theta, omega, alpha


def scenarios():
    pa, pb = 61.14, 15.14
    paper_v = lambda tt: 0.8 + bezier(tt)
    sine_v = lambda tt: 0.9 * np.sin(2 * np.pi * 0.5 * tt)
    return [
        dict(key="a", name="(a) paper open loop, 1 kHz, noise 1e-3", a=pa, b=pb, mu=2.0,
             vin=paper_v, duration=2.0, rate=1000.0, x0=(100.0, 0.0), noise=1e-3, algobs_mu=0.0,
             seed=1),
        dict(key="b", name="(b) 0.9 sin(2 pi 0.5 t), reversals, 1 kHz, noise 1e-3", a=pa, b=pb,
             mu=2.0, vin=sine_v, duration=4.0, rate=1000.0, x0=(0.0, 0.0), noise=1e-3,
             algobs_mu=2.0, seed=2),
        dict(key="c", name="(c) A 23.7, B 4.3, mu 1, 2 kHz, noise 5e-4", a=23.7, b=4.3, mu=1.0,
             vin=paper_v, duration=2.0, rate=2000.0, x0=(100.0, 0.0), noise=5e-4, algobs_mu=0.0,
             seed=3),
    ]


def make_log(sc):
    t, theta, omega, alpha = simulate(sc["a"], sc["b"], sc["mu"], sc["vin"], sc["duration"],
                                      sc["rate"], *sc["x0"])
    rng = np.random.default_rng(sc["seed"])
    y = theta + sc["noise"] * rng.standard_normal(t.size)
    u = np.array([sc["vin"](tt) for tt in t])
    return dict(t=t, theta=theta, omega=omega, alpha=alpha, y=y, u=u)


# ---------------------------------------------------------------------------------------------
# algobs


def write_csv(path, t, y, u):
    with open(path, "w") as f:
        f.write("t,position,input\n")
        for a, b, c in zip(t, y, u):
            f.write(f"{float(a)!r},{float(b)!r},{float(c)!r}\n")


def algobs_two_sided(exe, csv, sc, window, extra=(), model=True):
    cmd = [exe, "estimate", "--input", csv]
    if model:
        cmd += ["--a", repr(float(sc["a"])), "--b", repr(float(sc["b"]))]
    cmd += ["--two-sided", "--std", "--window",
            window if isinstance(window, str) else repr(float(window))]
    if sc["algobs_mu"]:
        cmd += ["--mu", repr(float(sc["algobs_mu"]))]
    cmd += list(extra)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    d = np.genfromtxt(io.StringIO(r.stdout), delimiter=",", names=True)
    return d, cmd


def rms_from(t, est, truth):
    m = t >= FROM - 1e-12
    return float(np.sqrt(np.mean((est[m] - truth[m]) ** 2)))


# ---------------------------------------------------------------------------------------------
# PyNumDiff and scipy


def pynumdiff_methods(quick):
    """(name, function, search_space_updates): PyNumDiff's default search space, except where
    a method is too slow for it (seconds per call); those keep the optimizer but fewer restarts."""
    import pynumdiff as pnd
    quick_set = [("savgoldiff", pnd.savgoldiff, {}), ("butterdiff", pnd.butterdiff, {}),
                 ("tvrdiff", pnd.tvrdiff, {}), ("smooth_acceleration", pnd.smooth_acceleration, {})]
    if quick:
        return quick_set
    # the fast ones first, the cvxpy TV methods (minutes each at 4000 samples) last
    ms = quick_set[:2] + [
        ("rtsdiff", pnd.rtsdiff, {}), ("waveletdiff", pnd.waveletdiff, {}),
        ("splinediff", pnd.splinediff, {}), ("spectraldiff", pnd.spectraldiff, {}),
        ("kerneldiff", pnd.kerneldiff, {}), ("finitediff", pnd.finitediff, {}),
        ("polydiff", pnd.polydiff, {}),
        # slow ones (cvxpy per sample or per window, CG iterations): reduced restarts,
        # the optimizer otherwise as is. Not run: rbfdiff (3 s per call at 2000
        # samples, 9 to 50 s at 4000; the optimizer needs some 250 calls per log).
        ("robustdiff", pnd.robustdiff, {"order": {2, 3}, "log_q": [4., 10.],
                                        "proc_huberM": [6.], "meas_huberM": [6.]}),
        ("lineardiff", pnd.lineardiff, {"kernel": {"friedrichs"}, "order": {2},
                                        "gamma": [1e-2], "window_size": [81, 161]}),
        ("iterative_velocity", pnd.iterative_velocity, {"num_iterations": [1],
                                                        "gamma": [1e-1, 10., 1e3]}),
    ] + quick_set[2:]
    return ms


class Masked:
    """A PyNumDiff method whose derivative is the truth before sample n0 (so the optimizer's
    RMSE over the whole log is sqrt(n_eval/n) times the RMS from n0 on); picklable for the
    optimizer's process pool."""

    def __init__(self, func, truth, n0):
        self.func, self.truth, self.n0 = func, truth, n0
        self.__name__ = func.__name__

    def __call__(self, x, dt, **kw):
        xh, dxh = self.func(x, dt, **kw)
        dxh = np.array(dxh, dtype=float, copy=True)
        dxh[: self.n0] = self.truth[: self.n0]
        return xh, dxh


def tune_pynumdiff(func, update, log, dt, n0):
    """pynumdiff.optimize on the truth, on the metric t >= FROM (see the module's docstring)."""
    import pynumdiff.optimize as po
    truth = log["omega"]

    wrapped = Masked(func, truth, n0)
    po.method_params_and_bounds[wrapped] = po.method_params_and_bounds[func]
    try:
        params, _ = po.optimize(wrapped, log["y"], dt, dxdt_truth=truth,
                                search_space_updates=update, padding=0, parallel=True)
    finally:
        del po.method_params_and_bounds[wrapped]
    _, dxh = func(log["y"], dt, **params)
    return params, rms_from(log["t"], np.asarray(dxh), truth)


def tune_savgol(log, dt):
    best = (np.inf, None)
    windows = sorted(set([int(w) | 1 for w in np.unique(np.round(np.geomspace(7, 2001, 80)))]))
    for order in (2, 3, 4, 5):
        for w in windows:
            if w <= order + 1 or w > log["y"].size:
                continue
            v = savgol_filter(log["y"], w, order, deriv=1, delta=dt, mode="interp")
            e = rms_from(log["t"], v, log["omega"])
            if e < best[0]:
                best = (e, dict(window_length=w, polyorder=order))
    return best[1], best[0]


# ---------------------------------------------------------------------------------------------


def fmt(x):
    return f"{x:.3e}"


def fmt_params(p):
    out = []
    for k, v in sorted(p.items()):
        if isinstance(v, float):
            v = f"{v:.4g}"
        out.append(f"{k}={v}")
    return ", ".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--algobs", default="target/release/algobs")
    ap.add_argument("--out", default="target/compare_pynumdiff.md")
    ap.add_argument("--json", default="target/compare_pynumdiff.json")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cache", default="target/compare_pynumdiff_cache.json",
                    help="tuned PyNumDiff results by scenario and method, reused on a rerun "
                         "(the logs are deterministic); --fresh ignores it")
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--cached-only", action="store_true",
                    help="tune nothing: only the cached PyNumDiff results (a table from a cut-short run)")
    ap.add_argument("--only", default="abc", help="scenario keys to run, e.g. ab")
    args = ap.parse_args()
    import pynumdiff
    tmp = tempfile.mkdtemp(prefix="compare_pynumdiff_")
    cache = {}
    if not args.fresh and os.path.exists(args.cache):
        with open(args.cache) as f:
            cache = json.load(f)
    results = []
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    md = io.StringIO()
    md.write(f"Velocity RMS error (rad/s) for t >= {FROM} s; algobs `estimate --two-sided` "
             f"against PyNumDiff {pynumdiff.__version__} (each method tuned on the truth by "
             f"`pynumdiff.optimize` on this metric) and `scipy.signal.savgol_filter` (grid-tuned "
             f"on the truth). algobs' window: the grid window with the smallest mean of its own "
             f"`velocity_std` column (no truth); algobs is given the true model, except in the rows "
             f"that say otherwise. Ratio: the method's RMS over the best PyNumDiff "
             f"method's.\n\n")
    all_hold = True
    for sc in scenarios():
        if sc["key"] not in args.only:
            continue
        t0 = time.time()
        log = make_log(sc)
        dt = 1.0 / sc["rate"]
        n0 = int(np.searchsorted(log["t"], FROM - 1e-12))
        csv = os.path.join(tmp, f"log_{sc['key']}.csv")
        write_csv(csv, log["t"], log["y"], log["u"])
        print(f"== {sc['name']}: {log['t'].size} samples, velocity in "
              f"[{log['omega'].min():.3f}, {log['omega'].max():.3f}] rad/s, reversals "
              f"{int(np.sum(np.diff(np.sign(log['omega'][log['omega'] != 0])) != 0))}",
              file=sys.stderr)
        rows = []
        # algobs over the window grid
        grid = []
        windows = [w for w in WINDOWS if w <= 2 * sc["duration"] + 1e-9]
        for w in windows:
            d, cmd = algobs_two_sided(args.algobs, csv, sc, w)
            grid.append(dict(window=w, rms=rms_from(log["t"], d["velocity"], log["omega"]),
                             std_mean=float(np.nanmean(d["velocity_std"])),
                             std_rms=float(np.sqrt(np.nanmean(d["velocity_std"] ** 2)))))
        pick = min(grid, key=lambda g: g["std_mean"])
        oracle = min(grid, key=lambda g: g["rms"])
        print("  algobs grid: " + "; ".join(f"{g['window']}: rms {g['rms']:.3e} std "
                                           f"{g['std_mean']:.3e}" for g in grid), file=sys.stderr)
        # The same rule with the model 1 % off (A and B both high), and with the model
        # identified from the log (`--identify`, where the log is long enough for it): the
        # rows that say what the exact model is worth.
        extra_rows = []
        sc_off = dict(sc, a=sc["a"] * 1.01, b=sc["b"] * 1.01)
        g_off = []
        for w in windows:
            d, _ = algobs_two_sided(args.algobs, csv, sc_off, w)
            g_off.append((float(np.nanmean(d["velocity_std"])), w,
                          rms_from(log["t"], d["velocity"], log["omega"])))
        s_off = min(g_off)
        best_off = min(g_off, key=lambda g: g[2])
        extra_rows.append(dict(method="algobs --two-sided, A and B 1 % high",
                               params=f"window {s_off[1]} s by the same rule (truth-best grid "
                                      f"window {best_off[1]} s: {best_off[2]:.2e})",
                               rms=s_off[2]))
        sc_id = dict(sc, algobs_mu=0.0)
        g_id = []
        for w in windows:
            try:
                d, _ = algobs_two_sided(args.algobs, csv, sc_id, w, extra=["--identify"],
                                        model=False)
            except RuntimeError as ex:
                msg = str(ex).split("error: ")[-1]
                msg = msg.split("(--identify): ")[-1].split("; or give")[0]
                g_id = msg.split(": a shorter")[0]
                break
            g_id.append((float(np.nanmean(d["velocity_std"])), w,
                         rms_from(log["t"], d["velocity"], log["omega"])))
        if isinstance(g_id, str):
            extra_rows.append(dict(method="algobs --two-sided --identify (no model given)",
                                   params=f"refused: {g_id}", rms=np.nan))
        else:
            s_id = min(g_id)
            extra_rows.append(dict(method="algobs --two-sided --identify (no model given)",
                                   params=f"window {s_id[1]} s by the same rule",
                                   rms=s_id[2]))
        cmd_shown = (f"algobs estimate --two-sided --std --a {sc['a']} --b {sc['b']}"
                     + (f" --mu {sc['algobs_mu']}" if sc["algobs_mu"] else "")
                     + f" --window {pick['window']}")
        # PyNumDiff
        pnd_rows = []
        for name, func, update in pynumdiff_methods(args.quick):
            key = f"{sc['key']}|{name}|{sorted((k, repr(v)) for k, v in update.items())}"
            if key in cache:
                r = cache[key]
                print(f"  {name}: {r['rms']:.3e} ({r['params']}) from the cache", file=sys.stderr)
                pnd_rows.append(r)
                continue
            if args.cached_only:
                pnd_rows.append(dict(method=f"pynumdiff.{name}", params="not tuned: the run was cut short (rerun without --cached-only)",
                                     rms=np.nan))
                continue
            t1 = time.time()
            try:
                params, e = tune_pynumdiff(func, update, log, dt, n0)
            except Exception as ex:  # report, do not hide
                print(f"  {name}: failed: {ex!r}", file=sys.stderr)
                pnd_rows.append(dict(method=f"pynumdiff.{name}", params=f"failed: {ex}",
                                     rms=np.nan, seconds=time.time() - t1))
                continue
            print(f"  {name}: {e:.3e} ({fmt_params(params)}) in {time.time() - t1:.0f} s",
                  file=sys.stderr)
            pnd_rows.append(dict(method=f"pynumdiff.{name}", params=fmt_params(params), rms=e,
                                 seconds=round(time.time() - t1, 1)))
            cache[key] = pnd_rows[-1]
            with open(args.cache, "w") as f:
                json.dump(cache, f, indent=1)
        sp, se = tune_savgol(log, dt)
        best_pnd = min((r for r in pnd_rows if np.isfinite(r["rms"])), key=lambda r: r["rms"])
        ratio = pick["rms"] / best_pnd["rms"]
        holds = ratio <= 0.5
        all_hold &= holds
        rows.append(dict(method="**algobs --two-sided**",
                         params=f"window {pick['window']} s (min mean velocity_std "
                                f"{pick['std_mean']:.2e})", rms=pick["rms"]))
        rows.append(dict(method="algobs --two-sided, truth-best grid window",
                         params=f"window {oracle['window']} s", rms=oracle["rms"]))
        rows += extra_rows
        rows += sorted(pnd_rows, key=lambda r: (not np.isfinite(r["rms"]), r["rms"]))
        rows.append(dict(method="scipy.signal.savgol_filter", params=fmt_params(sp), rms=se))
        md.write(f"### {sc['name']}\n\n`{cmd_shown}`: **{fmt(pick['rms'])}**, "
                 f"{ratio:.3f} of PyNumDiff's best ({best_pnd['method']}, "
                 f"{fmt(best_pnd['rms'])}): half or less **{'holds' if holds else 'FAILS'}**."
                 f"\n\n| method | tuned parameters | velocity RMS (rad/s) | / best PyNumDiff |\n"
                 f"|---|---|---|---|\n")
        for r in rows:
            rr = r["rms"] / best_pnd["rms"] if np.isfinite(r["rms"]) else np.nan
            md.write(f"| {r['method']} | {r['params']} | "
                     f"{fmt(r['rms']) if np.isfinite(r['rms']) else '-'} | "
                     f"{f'{rr:.3f}' if np.isfinite(rr) else '-'} |\n")
        md.write("\nalgobs' window grid (s: velocity RMS, mean velocity_std): "
                 + "; ".join(f"{g['window']}: {g['rms']:.2e}, {g['std_mean']:.2e}"
                             for g in grid) + "\n\n")
        results.append(dict(scenario=sc["name"], grid=grid, pick=pick, oracle=oracle,
                            pynumdiff=pnd_rows, savgol=dict(params=sp, rms=se),
                            ratio_to_best=ratio, holds=bool(holds)))
        print(f"  done in {time.time() - t0:.0f} s; algobs / best PyNumDiff = {ratio:.3f}",
              file=sys.stderr)
        with open(args.out, "w") as f:  # after each log, so that a cut-short run leaves its part
            f.write(md.getvalue())
    md.write(f"Done-when bullet 1 (algobs <= half of PyNumDiff's best on every log): "
             f"**{'holds' if all_hold else 'does not hold'}**.\n")
    text = md.getvalue()
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w") as f:
        f.write(text)
    with open(args.json, "w") as f:
        json.dump(results, f, indent=1, default=str)
    print(text)


if __name__ == "__main__":
    main()

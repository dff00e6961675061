"""The Python package's benchmark: algobs.estimate on 1e6 samples of a
uniform log against scipy.signal.savgol_filter(y, 101, 2, deriv=1) in the same run, the ratio,
the time on a jittered log, and PyNumDiff's fastest comparable method when it is installed.

    target/py-venv/bin/python scripts/bench_python.py [--samples 1000000] [--repeats 5]

Best of `--repeats` runs (15) for the uniform log, of a third of them for the others (this
2-core machine is shared with other jobs: the minimum is the run least disturbed; compare
within one run). One
BLAS thread (OPENBLAS_NUM_THREADS=1, set here before numpy loads) so that no idle BLAS thread
spins beside the timed code; savgol_filter's convolution is single-threaded either way.
"""

import argparse
import json
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.signal import savgol_filter  # noqa: E402

import algobs  # noqa: E402


def best(f, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, default=1_000_000)
    p.add_argument("--repeats", type=int, default=15)
    args = p.parse_args()
    n, reps = args.samples, args.repeats
    rate = 1000.0
    # The paper's motor with reversals (sine input), encoder noise 1e-3, n samples at 1 kHz.
    sim = algobs.simulate(duration=(n - 1) / rate, rate=rate, noise=1e-3, seed=1,
                          sine_frequency=0.5, amplitude=3.0)
    t, y, u = sim.t, sim.measured, sim.input
    assert len(t) == n
    h = 1.0 / rate
    kw = dict(a=61.14, b=15.14, window=0.1)

    rows = {}
    rows["algobs.estimate (default: batch form)"] = best(lambda: algobs.estimate(t, y, u, **kw), reps)
    rows["algobs.estimate(exact=True) (per-sample path)"] = best(
        lambda: algobs.estimate(t, y, u, exact=True, **kw), reps)
    rows["scipy savgol_filter(y, 101, 2, deriv=1)"] = best(
        lambda: savgol_filter(y, 101, 2, deriv=1, delta=h), reps)
    # A jittered log (+-20 % of the step): the per-sample path on the rows' own times.
    rng = np.random.default_rng(2)
    tj = t + rng.uniform(-0.2 * h, 0.2 * h, n)
    tj[0] = 0.0
    rows["algobs.estimate, +-20 % jittered steps"] = best(lambda: algobs.estimate(tj, y, u, **kw), max(1, reps // 3))

    pynumdiff_rows = {}
    try:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import pynumdiff
        cands = {
            "pynumdiff.butterdiff(filter_order=2, cutoff_freq=0.05)":
                lambda: pynumdiff.butterdiff(y, h, filter_order=2, cutoff_freq=0.05),
            "pynumdiff.kerneldiff('uniform', window_size=101)":
                lambda: pynumdiff.kerneldiff(y, h, kernel="uniform", window_size=101),
            "pynumdiff.savgoldiff(degree=2, window_size=101, smoothing_win=101)":
                lambda: pynumdiff.savgoldiff(y, h, degree=2, window_size=101, smoothing_win=101),
        }
        for name, f in cands.items():
            try:
                pynumdiff_rows[name] = best(f, max(1, reps // 3))
            except Exception as e:  # an API change: report, go on
                print(f"{name}: {type(e).__name__}: {e}")
    except ImportError:
        print("PyNumDiff is not installed (pip install pynumdiff): skipped")

    ours = rows["algobs.estimate (default: batch form)"]
    sg = rows["scipy savgol_filter(y, 101, 2, deriv=1)"]
    print(f"{n} samples at 1 kHz, best of {reps} (jittered and PyNumDiff: best of {max(1, reps // 3)})")
    print(f"{'':<68} {'time (ms)':>10} {'samples/s':>10}")
    for name, s in {**rows, **pynumdiff_rows}.items():
        print(f"{name:<68} {1e3 * s:>10.2f} {n / s:>10.3g}")
    print(f"savgol_filter / algobs.estimate: {sg / ours:.2f}x")
    print(f"savgol_filter / algobs.estimate(exact=True): {sg / rows['algobs.estimate(exact=True) (per-sample path)']:.2f}x")
    if pynumdiff_rows:
        fastest = min(pynumdiff_rows, key=pynumdiff_rows.get)
        print(f"PyNumDiff's fastest here, {fastest}: {pynumdiff_rows[fastest] / ours:.2f}x algobs.estimate's time")
    print(json.dumps({"samples": n, "seconds": {**rows, **pynumdiff_rows}, "ratio_savgol": sg / ours}))


if __name__ == "__main__":
    main()

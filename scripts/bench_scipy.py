"""Time scipy.signal.lfilter on FIRs of the finite-memory observer's length, in the same run as
`algobs bench`, and print the ratio. Usage: python3 scripts/bench_scipy.py ALGOBS_BENCH.json"""
import json
import sys
import time

import numpy as np
from scipy import signal

n = 1_000_000
taps = 101  # window 0.1 s at 1 kHz
rng = np.random.default_rng(1)
x = np.sin(2.0 * np.arange(n) * 1e-3) + 1e-3 * rng.random(n)
u = np.cos(3.0 * np.arange(n) * 1e-3)
kernels = [rng.standard_normal(taps) for _ in range(6)]  # position and input kernel per output


def best(f, repeats=5):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def three_outputs_lfilter():
    for q in range(3):
        signal.lfilter(kernels[2 * q], [1.0], x) + signal.lfilter(kernels[2 * q + 1], [1.0], u)


def three_outputs_fftconvolve():
    for q in range(3):
        signal.fftconvolve(x, kernels[2 * q])[:n] + signal.fftconvolve(u, kernels[2 * q + 1])[:n]


rows = json.load(open(sys.argv[1]))
ours = {r["name"]: r["samples_per_second"] for r in rows}
t_lf = best(three_outputs_lfilter)
t_fft = best(three_outputs_fftconvolve)
print(f"{'estimator':58} {'samples/s':>14} {'ns/sample':>10}")
for name, sps in ours.items():
    print(f"{name:58} {sps:14.4g} {1e9 / sps:10.2f}")
for name, t in [("scipy.signal.lfilter, 6 FIRs of 101 taps (3 outputs)", t_lf), ("scipy.signal.fftconvolve, same FIRs", t_fft)]:
    print(f"{name:58} {n / t:14.4g} {t * 1e9 / n:10.2f}")
for name in ["finite-memory, batch (arrays, 8 lanes)", "finite-memory, sliding O(1) update"]:
    ours_sps = ours[name]
    print(f"\n{name} / scipy lfilter: {ours_sps / (n / t_lf):.1f}x; / scipy fftconvolve: {ours_sps / (n / t_fft):.1f}x", end="")
print()

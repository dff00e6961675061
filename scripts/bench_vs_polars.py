"""The polars pipeline that `algobs estimate` is timed against, in one Python process:
read the CSV, velocity and acceleration by numpy gradients, write the same seven columns
(t, position, input, velocity, acceleration, ready, disturbance) with the same header.

usage: bench_vs_polars.py INPUT.csv OUTPUT.csv [RUNS]

Prints one line: the seconds of each run of read + gradients + write (from before
`read_csv` to after `write_csv`, the imports and the interpreter's start-up excluded; the
runs one after the other in this process), then the seconds of the imports.
"""
import sys
import time

start = time.perf_counter()
import numpy as np  # noqa: E402
import polars as pl  # noqa: E402

imports = time.perf_counter() - start
src, dst = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 2
times = []
for _ in range(runs):
    t0 = time.perf_counter()
    df = pl.read_csv(src)
    t = df["t"].to_numpy()
    x = df["position"].to_numpy()
    v = np.gradient(x, t)
    a = np.gradient(v, t)
    out = df.select(["t", "position", "input"]).with_columns(
        pl.Series("velocity", v),
        pl.Series("acceleration", a),
        pl.lit(1).alias("ready"),
        pl.lit(None, dtype=pl.Float64).alias("disturbance"),
    )
    out.write_csv(dst)
    times.append(time.perf_counter() - t0)
    del df, out, t, x, v, a
print(" ".join(f"{s:.3f}" for s in times), f"{imports:.3f}")

"""The polars pipeline that `algobs estimate` is timed against, in one Python process:
read the CSV, velocity and acceleration by numpy gradients, write the same seven columns
(t, position, input, velocity, acceleration, ready, disturbance).

usage: bench_vs_polars.py INPUT.csv OUTPUT.csv  (prints the wall time in seconds)
"""
import sys
import time

start = time.perf_counter()
import numpy as np  # noqa: E402
import polars as pl  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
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
print(f"{time.perf_counter() - start:.3f}")

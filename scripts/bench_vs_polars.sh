#!/usr/bin/env bash
# `algobs estimate` against polars (read, numpy gradients, write the same seven columns) on a
# generated CSV log, in one run: wall time of each process and peak memory (/usr/bin/time -v).
# usage: scripts/bench_vs_polars.sh [ROWS]   (default 2000000)
# polars and numpy are installed with pip into a venv under target/ when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
rows=${1:-2000000}
py=python3
if ! $py -c "import polars, numpy" 2>/dev/null; then
    venv=target/bench-venv
    [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
    "$venv/bin/python" -c "import polars, numpy" 2>/dev/null ||
        "$venv/bin/python" -m pip install --quiet polars numpy
    py="$venv/bin/python"
fi
cargo build --release -q -p algobs-cli
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
log="$dir/log.csv"
# The paper's motor at 1 kHz under a sine input (a crude integration: the values only need
# to be realistic numbers).
$py - "$log" "$rows" <<'PY'
import sys
import numpy as np
path, n = sys.argv[1], int(sys.argv[2])
h, a = 1e-3, 61.14
t = np.arange(n) * h
u = 0.5 + 0.3 * np.sin(2 * np.pi * 2 * t)
x = np.cumsum(h * np.cumsum(h * a * u) * 0.2)
np.savetxt(path, np.column_stack([t, x, u]), delimiter=",", header="t,position,input",
           comments="", fmt="%.17g")
PY
echo "log: $rows rows, $(du -h "$log" | cut -f1)"
measure() {
    # wall seconds and peak resident MB of a command
    /usr/bin/time -v "$@" 2>"$dir/time" >"$dir/stdout" || { cat "$dir/time" >&2; exit 1; }
    wall=$(grep 'Elapsed (wall clock)' "$dir/time" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
    peak=$(grep 'Maximum resident' "$dir/time" | awk '{printf "%.0f", $NF / 1024}')
    echo "$wall $peak"
}
read -r a_wall a_peak < <(measure ./target/release/algobs estimate --input "$log" \
    --a 61.14 --b 15.14 --output "$dir/algobs.csv")
read -r p_wall p_peak < <(measure "$py" scripts/bench_vs_polars.py "$log" "$dir/polars.csv")
echo "algobs estimate: ${a_wall} s, peak ${a_peak} MB"
echo "polars + numpy : ${p_wall} s, peak ${p_peak} MB (one Python process; $(cat "$dir/stdout") s of it from the imports on)"
[ "$(head -1 "$dir/algobs.csv")" = "$(head -1 "$dir/polars.csv")" ] || echo "warning: the headers differ"

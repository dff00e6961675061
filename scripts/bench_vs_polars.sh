#!/usr/bin/env bash
# `algobs estimate` against polars (read, numpy gradients, write the same seven columns) on two
# generated CSV logs of ROWS rows, in one run:
#   short: short numbers (`0.001,0.123456,0.504`: time to 3 decimals, position to 6, input to
#          3, trailing zeros dropped);
#   full:  what `algobs simulate --rate 1000` writes (full-precision numbers).
# What each side's time covers:
#   polars: inside one Python process, from before `read_csv` to after `write_csv` (the
#           interpreter's start-up and the imports excluded); two runs one after the other in
#           that process, the best taken (`polars_s`); and that plus the imports of numpy and
#           polars in that process (`+imports_s`: the time from the imports on);
#   algobs: the wall time of the whole `algobs estimate --input LOG --a 61.14 --b 15.14
#           --output OUT` command (process start to exit, the output file renamed into place);
#           two runs, the best taken; its peak resident memory (the larger of the two).
# The load (`uptime`) is printed with each measurement: the machine may be shared.
# usage: [ALGOBS=PATH] scripts/bench_vs_polars.sh [ROWS]   (default 2000000)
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
# ALGOBS=PATH times another build of algobs (an older commit's, say) instead of this tree's.
if [ -n "${ALGOBS:-}" ]; then
    algobs=$ALGOBS
else
    cargo build --release -q -p algobs-cli
    algobs=./target/release/algobs
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# The short numbers: a sine-driven motion (the values only need to be realistic numbers).
$py - "$dir/short.csv" "$rows" <<'PY'
import sys
import numpy as np
path, n = sys.argv[1], int(sys.argv[2])
t = np.arange(n) / 1000
x = np.cumsum(np.sin(3 * t) * 1e-3) + 0.1
u = 0.5 + 0.3 * np.sin(2 * np.pi * 2 * t)
def text(fmt, a):
    return [(fmt % v).rstrip("0").rstrip(".") for v in a.tolist()]
with open(path, "w") as f:
    f.write("t,position,input\n")
    f.writelines(f"{a},{b},{c}\n" for a, b, c in zip(text("%.3f", t), text("%.6f", x), text("%.3f", u)))
PY
# The full-precision numbers: the paper's motor as algobs simulates it, ROWS rows at 1 kHz.
duration=$($py -c "print(($rows - 1) / 1000)")
$algobs simulate --duration "$duration" --rate 1000 --output "$dir/full.csv"
# Wall seconds and peak resident KB of a command (/usr/bin/time, else getrusage).
measure() {
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f "%e %M" -o "$dir/time" "$@" >/dev/null
        cat "$dir/time"
    else
        $py - "$@" <<'PY'
import resource, subprocess, sys, time
t0 = time.perf_counter()
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
wall = time.perf_counter() - t0
print(f"{wall:.2f} {resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss}")
PY
    fi
}
load() { uptime | sed 's/.*load average: //; s/,.*//'; }
printf '%-9s %-6s %9s %10s %9s %7s %7s %8s %s\n' rows numbers polars_s +imports_s algobs_s ratio ratio_i peak_MB "load (1 min: polars, algobs)"
for style in short full; do
    log="$dir/$style.csv"
    [ "$(wc -l <"$log")" -eq $((rows + 1)) ] || { echo "$style: not $rows rows" >&2; exit 1; }
    # (Each side starts with the files written before it on disk: no writeback of earlier
    # outputs during the timing.)
    sync
    l1=$(load)
    read -r p1 p2 imports < <($py scripts/bench_vs_polars.py "$log" "$dir/polars.csv" 2)
    sync
    l2=$(load)
    read -r a1 m1 < <(measure $algobs estimate --input "$log" --a 61.14 --b 15.14 --output "$dir/algobs.csv")
    sync
    read -r a2 m2 < <(measure $algobs estimate --input "$log" --a 61.14 --b 15.14 --output "$dir/algobs.csv")
    [ "$(head -1 "$dir/algobs.csv")" = "$(head -1 "$dir/polars.csv")" ] || echo "warning: the headers differ" >&2
    [ "$(wc -l <"$dir/algobs.csv")" -eq $((rows + 1)) ] || echo "warning: algobs wrote another row count" >&2
    $py - "$rows" "$style" "$p1" "$p2" "$imports" "$a1" "$a2" "$m1" "$m2" "$l1" "$l2" <<'PY'
import sys
rows, style, p1, p2, imports, a1, a2, m1, m2, l1, l2 = sys.argv[1:]
p, a = min(float(p1), float(p2)), min(float(a1), float(a2))
pi = p + float(imports)
peak = max(int(m1), int(m2)) / 1024
print(f"{rows:<9} {style:<6} {p:9.3f} {pi:10.3f} {a:9.3f} {a / p:7.2f} {a / pi:7.2f} {peak:8.1f} {l1}, {l2}")
PY
done
echo "(polars_s: best of 2 runs in one Python process, read_csv to write_csv; +imports_s: that plus the"
echo " process's imports of numpy and polars; algobs_s: best of 2 whole commands; ratio = algobs_s /"
echo " polars_s, ratio_i = algobs_s / +imports_s; peak: algobs' peak resident memory)"

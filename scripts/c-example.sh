#!/usr/bin/env bash
# The C API from C: build the static library (crates/algobs-c) and examples/c/estimate.c with
# gcc, simulate a log, run the C example and `algobs estimate` on it, and check that every
# estimate agrees to 1e-12 relative: f64 (smooth input, held input, the friction-switch
# model) and f32 (`--f32` against `--precision f32`: the same float operations, so the same
# bits). Exit 0 when they do.
#
#   scripts/c-example.sh        (WORK=dir keeps the files there; default a temporary folder)
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
work=${WORK:-$(mktemp -d)}
[ -n "${WORK:-}" ] || trap 'rm -rf "$work"' EXIT
mkdir -p "$work"

echo "== build: libalgobs_c.a, the algobs CLI, the log simulator"
cargo build --release -p algobs-c -p algobs-cli
cargo build --release -p algobs-c --example simulate_log
lib=target/release/libalgobs_c.a
gcc -std=c11 -O2 -Wall -Wextra -Werror -Icrates/algobs-c/include examples/c/estimate.c "$lib" \
    -lm -lpthread -ldl -o "$work/estimate"

echo "== a simulated log: 2 s at 1 kHz with jittered stamps, reversals, noise 1e-4 rad"
target/release/examples/simulate_log csv --rate 1000 --seconds 2 --jitter 0.2 > "$work/log.csv"
echo "$(($(wc -l < "$work/log.csv") - 1)) rows"

status=0
for variant in "smooth:" "hold:--hold" "mu:--mu 2" "f32:--f32"; do
  name=${variant%%:*}
  c_args=${variant#*:}
  cli_args=""
  case $name in
    hold) cli_args="--input-model hold" ;;
    mu) cli_args="--mu 2" ;;
    f32) cli_args="--precision f32" ;;
  esac
  # shellcheck disable=SC2086
  "$work/estimate" --window 0.1 $c_args < "$work/log.csv" > "$work/c_$name.csv"
  # shellcheck disable=SC2086
  target/release/algobs estimate --input "$work/log.csv" --a 61.14 --b 15.14 --window 0.1 \
      $cli_args --output "$work/cli_$name.csv" 2>/dev/null
  if ! paste -d';' "$work/c_$name.csv" "$work/cli_$name.csv" | awk -F'[,;]' -v name="$name" '
    function rel(a, b,   d, m) {
      d = a - b; if (d < 0) d = -d
      m = (a < 0 ? -a : a); if ((b < 0 ? -b : b) > m) m = (b < 0 ? -b : b)
      return d == 0 ? 0 : d / m
    }
    NR == 1 { if ($0 != "t,position,input,velocity,acceleration,ready,disturbance;t,position,input,velocity,acceleration,ready,disturbance") { print name ": headers differ: " $0; bad = 1 }; next }
    {
      if (NF != 14) { print name ": line " NR ": field count " NF; bad = 1; exit }
      if ($6 != $13) { print name ": line " NR ": ready " $6 " vs " $13; bad = 1; exit }
      for (j = 4; j <= 7; j++) {
        if (j == 6) continue
        if (($j == "") != ($(j + 7) == "")) { print name ": line " NR ": column " j " empty in one only"; bad = 1; exit }
        if ($j == "") continue
        r = rel($j + 0, $(j + 7) + 0)
        if (r > worst) worst = r
        if (r > 1e-12) { print name ": line " NR ": column " j ": C " $j " vs CLI " $(j + 7) " (relative " r ")"; bad = 1; exit }
        n++
      }
      ready += $6
    }
    END {
      if (!bad && n == 0) { print name ": no estimates"; bad = 1 }
      if (!bad) printf "%s: C example = algobs estimate on %d rows (%d ready, %d numbers): max relative difference %.3g\n", name, NR - 1, ready, n, worst
      exit bad
    }'; then
    status=1
  fi
done
echo "c-example: $(( $(date +%s) - start )) s"
if [ $status -ne 0 ]; then
  echo "c-example: MISMATCH" >&2
fi
exit $status

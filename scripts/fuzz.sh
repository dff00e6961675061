#!/usr/bin/env bash
# Run every fuzz target for a bounded time (default 600 s each) with cargo-fuzz (libFuzzer).
# Usage: scripts/fuzz.sh [seconds-per-target] [target ...]
# Needs: cargo install cargo-fuzz. Runs on the stable toolchain without a sanitizer
# (-s none; RUSTC_BOOTSTRAP lets cargo-fuzz pass its flags), so it finds panics, aborts and
# assertion failures, not memory errors (the code forbids unsafe anyway).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(csv_log mat_log observer_update); fi
mkdir -p fuzz/corpus/mat_log fuzz/corpus/csv_log fuzz/corpus/observer_update
# Seeds: the EMPS files when they are beside the checkout.
if [ -f ../shared/data/emps/DATA_EMPS.mat ]; then
  tail -c +129 ../shared/data/emps/DATA_EMPS.mat > fuzz/corpus/mat_log/emps_body
  head -c 4000 ../shared/data/emps/emps_estimation.csv > fuzz/corpus/csv_log/emps_head.csv
fi
printf 't,position,input\n0,0,1\n0.001,0.1,1\n' > fuzz/corpus/csv_log/small.csv
for t in "${targets[@]}"; do
  echo "== fuzzing $t for $secs s"
  start=$(date +%s)
  RUSTC_BOOTSTRAP=1 cargo fuzz run -s none "$t" "fuzz/corpus/$t" -- -max_total_time="$secs" -rss_limit_mb=4096 2>&1 | tail -n 5
  echo "== $t: ran $(( $(date +%s) - start )) s, exit ${PIPESTATUS[0]}"
done

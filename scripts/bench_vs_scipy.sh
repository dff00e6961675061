#!/usr/bin/env bash
# algobs' batch throughput against scipy.signal.lfilter on FIRs of the same length, in one run.
# Installs numpy and scipy with pip when they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -c "import scipy.signal" 2>/dev/null || python3 -m pip install --quiet numpy scipy
cargo build --release -q -p algobs-cli
out=$(mktemp)
./target/release/algobs bench --samples 1000000 --json > "$out"
python3 scripts/bench_scipy.py "$out"
rm -f "$out"

#!/usr/bin/env bash
# algobs estimate --two-sided against PyNumDiff (truth-tuned by its own optimizer) and
# scipy.signal.savgol_filter on three noisy logs; then the EMPS
# force residual (bullet 3) with scripts/emps_force_residual.py.
# A venv under target/ gets numpy, scipy, pynumdiff and cvxpy (for PyNumDiff's TV methods)
# where missing. The tuning takes about two hours on 2 cores (cached in
# target/compare_pynumdiff_cache.json; --fresh retunes). Arguments go to compare_pynumdiff.py;
# the table lands in target/compare_pynumdiff.md.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/venv-compare
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import numpy, scipy, pynumdiff, cvxpy" 2>/dev/null \
    || "$venv/bin/pip" install --quiet numpy scipy pynumdiff cvxpy
cargo build --release -q -p algobs-cli
"$venv/bin/python" scripts/compare_pynumdiff.py "$@"
if [ -f ../shared/data/emps/DATA_EMPS.mat ]; then
    "$venv/bin/python" scripts/emps_force_residual.py
fi

#!/usr/bin/env bash
# The tests (README's command): the workspace's cargo tests, then the Python package
# (crates/algobs-py) built into a virtual environment and its pytest suite.
# Needs a Rust toolchain and python3 with venv/pip (pip fetches maturin and the test
# dependencies once). Idempotent: a second run reuses the environment (target/py-venv, or
# $ALGOBS_VENV) and cargo's build in target/, so it rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

# (ALGOBS_SKIP_CARGO=1: the Python part alone, for work on the package.)
if [ "${ALGOBS_SKIP_CARGO:-}" != 1 ]; then
  echo "== cargo test --release --workspace"
  cargo test --release --workspace
fi

venv=${ALGOBS_VENV:-target/py-venv}
python=${PYTHON:-python3}
deps=(pytest numpy scipy pandas dask distributed "maturin>=1.9.4,<2")

echo "== Python: crates/algobs-py into $venv"
if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv "$venv"
fi
venv=$(cd "$venv" && pwd)
# The venv's maturin builds the package (no build isolation: no download per run).
export PATH="$venv/bin:$PATH"
stamp="$venv/.algobs-test-deps"
if [ "$(cat "$stamp" 2>/dev/null)" != "${deps[*]}" ]; then
  "$venv/bin/python" -m pip install -q "${deps[@]}"
  echo "${deps[*]}" >"$stamp"
fi
t0=$(date +%s)
"$venv/bin/python" -m pip install -q --no-build-isolation --no-deps --force-reinstall ./crates/algobs-py
echo "built and installed the package in $(( $(date +%s) - t0 )) s"

echo "== pytest crates/algobs-py/tests"
# No __pycache__ or .pytest_cache left in the work tree.
PYTHONDONTWRITEBYTECODE=1 "$venv/bin/python" -m pytest -q -p no:cacheprovider crates/algobs-py/tests

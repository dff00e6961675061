#!/usr/bin/env bash
# The tests (README's command): the workspace's cargo tests, then the Python package
# (crates/algobs-py) built into a virtual environment and its pytest suite, then every shell
# and Python snippet of README.md and docs/guide/ (scripts/check_snippets.py).
# Needs a Rust toolchain and python3 with venv/pip (pip fetches maturin and the test
# dependencies once). Idempotent: a second run reuses the environment (target/py-venv, or
# $ALGOBS_VENV) and cargo's build in target/, so it rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

# (ALGOBS_SKIP_CARGO=1: the Python part and the snippets alone, for work on the package or the
# docs; ALGOBS_SKIP_SNIPPETS=1: no snippets.)
if [ "${ALGOBS_SKIP_CARGO:-}" != 1 ]; then
  echo "== cargo test --release --workspace"
  cargo test --release --workspace
fi

venv=${ALGOBS_VENV:-target/py-venv}
python=${PYTHON:-python3}
# (mcap, mcap-ros2-support, robotpy-wpiutil, wpilib, pyarrow: the log formats' own writers, for
# tests/test_formats.py and the guide's formats page.)
deps=(pytest numpy scipy pandas dask distributed "maturin>=1.9.4,<2" mcap mcap-ros2-support robotpy-wpiutil wpilib pyarrow)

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
# python3, as the venv's pip script: the extension's build then sees the same interpreter path
# as a snippet's `pip install` does, and cargo reuses it instead of rebuilding pyo3.
"$venv/bin/python3" -m pip install -q --no-build-isolation --no-deps --force-reinstall ./crates/algobs-py
echo "built and installed the package in $(( $(date +%s) - t0 )) s"

echo "== pytest crates/algobs-py/tests"
# No __pycache__ or .pytest_cache left in the work tree.
PYTHONDONTWRITEBYTECODE=1 "$venv/bin/python" -m pytest -q -p no:cacheprovider crates/algobs-py/tests

if [ "${ALGOBS_SKIP_SNIPPETS:-}" != 1 ]; then
  echo "== snippets: every sh and python block of README.md and docs/guide/*.md"
  # With the venv first on PATH (exported above): the snippets' python3 and pip are its own.
  "$venv/bin/python" scripts/check_snippets.py --python "$venv/bin/python"
fi

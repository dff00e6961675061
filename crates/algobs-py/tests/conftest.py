"""Shared fixtures: the repository, the CLI binary (built when missing), logs written as the
CLI reads them (shortest round-trip digits, so the CLI parses the very same doubles)."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import algobs

ROOT = pathlib.Path(__file__).resolve().parents[3]
EMPS = ROOT.parent / "shared" / "data" / "emps" / "DATA_EMPS.mat"
EMPS_GAIN = 35.15065188248547


@pytest.fixture(scope="session")
def cli():
    """The `algobs` binary of this checkout (target/release/algobs, built if absent)."""
    exe = pathlib.Path(os.environ.get("ALGOBS_CLI", ROOT / "target" / "release" / "algobs"))
    if not exe.exists():
        if shutil.which("cargo") is None:
            pytest.skip("no algobs binary and no cargo to build it")
        subprocess.run(["cargo", "build", "--release", "-p", "algobs-cli"], cwd=ROOT, check=True)
    return exe


def write_csv(path, t, position, input):
    """A log as `t,position,input` with every double in its shortest round-trip digits."""
    with open(path, "w") as f:
        f.write("t,position,input\n")
        for row in zip(np.asarray(t).tolist(), np.asarray(position).tolist(), np.asarray(input).tolist()):
            f.write("%r,%r,%r\n" % row)
    return path


def run_cli(cli, *args):
    r = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def read_cli_estimates(path):
    """The CLI's output CSV as arrays (empty fields: NaN)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f]
    cols = {}
    for j, name in enumerate(header):
        cols[name] = np.array([float(r[j]) if r[j] != "" else np.nan for r in rows])
    cols["ready"] = cols["ready"] == 1.0
    return cols


@pytest.fixture(scope="session")
def noisy_log(tmp_path_factory):
    """Six seconds of the paper's motor with reversals (sine input), noise 1e-3, 1 kHz."""
    sim = algobs.simulate(duration=6.0, noise=1e-3, seed=7, sine_frequency=0.5, amplitude=3.0)
    path = write_csv(tmp_path_factory.mktemp("logs") / "noisy.csv", sim.t, sim.measured, sim.input)
    return sim, path


def assert_close_to_cli(got, want, name, scale=None):
    """Within 1e-9 of the CLI's numbers, relative to their range (`scale`, default the
    array's largest magnitude, at least 1). The batch form rounds differently from the
    per-sample path: velocity about 1e-10 rad/s; acceleration and disturbance, which come from
    the same sums as `A u - B theta'` (tens of rad/s^2 here), a few 1e-9 rad/s^2, so their
    range is the acceleration's (pass `scale`)."""
    if scale is None:
        scale = float(np.nanmax(np.abs(want)))
    scale = max(1.0, scale)
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want), err_msg=name)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * scale, err_msg=name)


def assert_same_numbers(got, want, rel=1e-12, path="$"):
    """Nested dicts/lists equal, numbers to `rel` (a MAT-file's time stamps are split from
    their doubles in the CLI, from their shortest digits for arrays: the last bits differ)."""
    if isinstance(want, dict):
        assert isinstance(got, dict) and set(got) == set(want), path
        for k in want:
            assert_same_numbers(got[k], want[k], rel, f"{path}.{k}")
    elif isinstance(want, float):
        assert abs(got - want) <= rel * max(1.0, abs(want)), (path, got, want)
    else:
        assert got == want, (path, got, want)


def acc_scale(cols, name):
    """The range of `name` for :func:`assert_close_to_cli`: the velocity's own; for the
    acceleration and the disturbance, the acceleration's."""
    if name == "velocity":
        return None
    return float(np.nanmax(np.abs(cols["acceleration"])))

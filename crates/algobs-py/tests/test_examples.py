"""The examples run: the quickstart, and the dask fleet (2 local workers, equal to serial)."""

import importlib.util
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "python"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_quickstart(tmp_path):
    pytest.importorskip("scipy")
    rows = load("quickstart").main(["--plot", str(tmp_path / "q.png")])
    (algobs_v, _), (grad_v, _) = rows[0][1:], rows[1][1:]
    assert algobs_v < 0.02 and grad_v > 10 * algobs_v


def test_quickstart_figure_shows_each_estimate_and_its_error():
    pytest.importorskip("scipy")
    import numpy as np

    q = load("quickstart")
    r = q.run(1e-3)
    title, panels = q.figure_data(r)
    assert "noise" in title and "RMS" in title
    assert [p["title"][:3] for p in panels] == ["(a)", "(b)", "(c)", "(d)", "(e)", "(f)"]
    for p in panels:
        assert p["ylabel"].endswith(("(rad/s)", "(rad/s\u00b2)")), p["ylabel"]
        lo, hi = p["ylim"]
        for s in p["series"]:
            assert s["label"], p["title"]
            y = s["y"][r["inside"]]
            assert np.all((y >= lo) & (y <= hi)), (p["title"], s["label"])
    # Every error panel (right column) gives each method's RMS error, the table's numbers.
    for p in panels[1::2]:
        assert all("RMS" in s["label"] for s in p["series"]), p["title"]
    (algobs_v, _), (grad_v, _), _ = [row[1:] for row in r["rows"]]
    labels = [s["label"] for s in panels[1]["series"]]
    assert f"algobs (RMS {algobs_v:.3g} rad/s)" in labels and f"{grad_v:.3g}" in panels[1]["title"]


def test_dask_fleet_with_two_workers_equals_serial(tmp_path):
    pytest.importorskip("distributed")
    fleet = load("fleet_dask")
    serial, parallel = fleet.main(["--folder", str(tmp_path / "fleet"), "--motors", "4", "--workers", "2"])
    assert parallel == serial and len(serial) == 4
    assert all(abs(d["coulomb"] - (2.0 + 0.25 * i)) < 0.15 for i, d in enumerate(serial[k] for k in sorted(serial)))

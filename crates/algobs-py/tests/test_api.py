"""The API's shape: array-likes in, numpy out, frames, read_log, simulate, help, the GIL."""

import threading
import time

import numpy as np
import pytest

import algobs

A, B = 61.14, 15.14


def test_result_arrays_and_dict():
    sim = algobs.simulate(duration=1.0, noise=1e-3)
    r = algobs.estimate(list(sim.t), sim.measured.tolist(), tuple(sim.input), a=A, b=B)
    assert r.velocity.dtype == np.float64 and r.ready.dtype == np.bool_
    assert np.isnan(r.velocity[:100]).all() and not np.isnan(r.velocity[100:]).any()
    assert set(r.to_dict()) == {"velocity", "acceleration", "disturbance", "ready", "restarted"}
    assert len(r) == len(sim.t)
    assert np.sqrt(np.mean((r.velocity[100:] - sim.omega[100:]) ** 2)) < 0.02
    assert "1001 rows" in repr(r)


def test_estimate_frame_pandas():
    pd = pytest.importorskip("pandas")
    sim = algobs.simulate(duration=1.0, noise=1e-3)
    df = pd.DataFrame({"time": sim.t, "theta": sim.measured, "volts": sim.input})
    out = algobs.estimate_frame(df, time="time", position="theta", input="volts", a=A, b=B)
    assert list(out.columns) == ["t", "position", "input", "velocity", "acceleration", "ready", "disturbance"]
    r = algobs.estimate(df["time"], df["theta"], df["volts"], a=A, b=B)
    np.testing.assert_array_equal(out["velocity"].to_numpy(), r.velocity)
    with pytest.raises(ValueError, match="no column named 'x'"):
        algobs.estimate_frame(df, time="x", position="theta", input="volts", a=A, b=B)


def test_estimate_frame_polars():
    pl = pytest.importorskip("polars")
    sim = algobs.simulate(duration=1.0, noise=1e-3)
    df = pl.DataFrame({"t": sim.t, "position": sim.measured, "input": sim.input})
    out = algobs.estimate_frame(df, a=A, b=B)
    assert isinstance(out, pl.DataFrame)


def test_read_log_csv_and_simulate(tmp_path):
    sim = algobs.simulate(duration=0.5, rate=2000, noise=0.0, initial_position=1.0)
    assert len(sim) == 1001 and sim.t[1] == 0.0005 and sim.measured[0] == 1.0
    p = tmp_path / "log.csv"
    p.write_text("# a comment\nT;Theta;V\n" + "".join(f"{a!r};{b!r};{c!r}\n" for a, b, c in zip(sim.t.tolist(), sim.theta.tolist(), sim.input.tolist())))
    log = algobs.read_log(p, time_col="t", position_col="theta", input_col="v")
    np.testing.assert_array_equal(log.position, sim.theta)
    t, x, u = log
    np.testing.assert_array_equal(u, sim.input)


def test_help_and_docstrings():
    for f in (algobs.estimate, algobs.identify, algobs.read_log, algobs.simulate,
              algobs.estimate_frame, algobs.FiniteMemoryObserver, algobs.FiniteMemoryObserver.update):
        assert f.__doc__ and len(f.__doc__) > 80, f
    assert "exact" in algobs.estimate.__doc__ and "on_bad_sample" in algobs.estimate.__doc__


def test_the_gil_is_released_during_estimate():
    n = 2_000_000
    t = np.arange(n) * 1e-3
    y = np.sin(t)
    u = np.cos(t)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    algobs.estimate(t, y, u, a=A, b=B, exact=True)
    t1 = time.perf_counter()
    done.set()
    th.join()
    during = [x for x in ticks if t0 < x < t1]
    # The other thread kept running while the estimate ran (no tick while the GIL was held).
    assert t1 - t0 > 0.02 and len(during) >= 3, (t1 - t0, len(during))


def test_the_namespace_is_the_api():
    public = {n for n in dir(algobs) if not n.startswith("_")}
    assert public == set(algobs.__all__), public ^ set(algobs.__all__)
    for name in ("np", "json", "math", "threading", "warnings", "annotations", "Any", "Dict", "Optional"):
        assert not hasattr(algobs, name), name
    assert algobs.Log.__module__ == "algobs"


def test_a_simulation_writes_a_log_the_cli_reads(tmp_path):
    sim = algobs.simulate(duration=10.0, noise=1e-3, sine_frequency=0.5, amplitude=3.0)
    path = tmp_path / "log.csv"
    sim.to_csv(path)
    log = algobs.read_log(str(path))
    assert np.array_equal(log.t, sim.t) and np.array_equal(log.position, sim.measured)
    assert np.array_equal(log.input, sim.input)
    sim.to_csv(tmp_path / "truth.csv", truth=True)
    header = (tmp_path / "truth.csv").read_text().splitlines()[0]
    assert header == "t,position,input,theta,velocity,acceleration"


def test_identify_on_two_seconds():
    # The window follows a short log (a tenth of it), as the CLI's.
    sim = algobs.simulate(duration=2.0, noise=1e-3, sine_frequency=0.5, amplitude=3.0)
    model = algobs.identify(sim.t, sim.measured, sim.input)
    assert abs(model.a / 61.14 - 1) < 0.05

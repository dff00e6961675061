"""The default estimate (the observer's batch form where the log allows it) equals the
per-sample path (exact=True, the CLI's) to 1e-9 of the range, and falls back to it
otherwise (then bit for bit)."""

import numpy as np
import pytest

import algobs
from conftest import acc_scale, assert_close_to_cli

A, B = 61.14, 15.14


@pytest.fixture(scope="module")
def sim():
    return algobs.simulate(duration=30.0, noise=1e-3, seed=11, sine_frequency=0.3, amplitude=3.0)


def both(t, x, u, **kw):
    return algobs.estimate(t, x, u, a=A, b=B, **kw), algobs.estimate(t, x, u, a=A, b=B, exact=True, **kw)


CASES = [
    {},
    {"window": 0.2},
    {"window": 0.03},
    {"input_model": "hold"},
    {"input_scale": 0.25, "position_scale": 4.0},
]


@pytest.mark.parametrize("kw", CASES)
def test_batch_form_equals_the_per_sample_path(sim, kw):
    fast, exact = both(sim.t, sim.measured, sim.input, **kw)
    np.testing.assert_array_equal(fast.ready, exact.ready)
    want = exact.to_dict()
    for name in ("velocity", "acceleration", "disturbance"):
        assert_close_to_cli(getattr(fast, name), want[name], name, acc_scale(want, name))


def test_a_log_in_milliseconds(sim):
    ms = sim.t * 1e3
    with pytest.warns(algobs.AlgobsWarning, match="time_scale"):
        algobs.estimate(ms, sim.measured, sim.input, a=A, b=B, window=100.0)
    fast, exact = both(ms, sim.measured, sim.input, time_scale=1e-3)
    np.testing.assert_allclose(fast.velocity, exact.velocity, rtol=0, atol=1e-9 * 10)


@pytest.mark.filterwarnings("ignore::algobs.AlgobsWarning")
@pytest.mark.parametrize("case", ["jitter", "counts", "mu", "long gap restart"])
def test_other_logs_take_the_per_sample_path(sim, case):
    t, x, u, kw = sim.t.copy(), sim.measured.copy(), sim.input, {}
    if case == "jitter":
        t[1:] += np.random.default_rng(0).uniform(-1e-4, 1e-4, len(t) - 1)
    elif case == "counts":
        x = np.round(x / (2 * np.pi / 4096))
        kw = {"position_scale": 2 * np.pi / 4096}
    elif case == "mu":
        kw = {"mu": 2.0}
    else:
        t[5000:] += 1.0
        kw = {"on_bad_sample": "restart"}
    fast, exact = both(t, x, u, **kw)
    for name in ("velocity", "acceleration", "disturbance", "ready", "restarted"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(exact, name), err_msg=name)

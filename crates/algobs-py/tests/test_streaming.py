"""The streaming observers equal the batch estimate (the CLI's row convention)."""

import math

import numpy as np
import pytest

import algobs
from conftest import acc_scale, assert_close_to_cli

A, B = 61.14, 15.14


def loop(obs, t, x, u):
    v, acc, d = (np.full(len(t), np.nan) for _ in range(3))
    for k in range(len(t)):
        e = obs.update(t[k], x[k], u[k])
        if e is not None:
            v[k], acc[k], d[k] = e.velocity, e.acceleration, e.disturbance
    return v, acc, d


@pytest.fixture(scope="module")
def log():
    sim = algobs.simulate(duration=4.0, noise=1e-3, seed=5, sine_frequency=0.5, amplitude=3.0)
    rng = np.random.default_rng(1)
    jitter = sim.t + rng.uniform(-2e-4, 2e-4, len(sim.t))  # +-20 % of the step
    jitter[0] = 0.0
    return sim, jitter


@pytest.mark.parametrize("kw", [{}, {"input_model": "hold"}, {"mu": 2.0}, {"window": 0.05, "step": 1e-3}])
def test_finite_memory_update_loop_equals_estimate(log, kw):
    sim, _ = log
    obs = algobs.FiniteMemoryObserver(a=A, b=B, **{"window": 0.1, **kw})
    got = loop(obs, sim.t, sim.measured, sim.input)
    kw = {k: v for k, v in kw.items() if k != "step"}
    exact = algobs.estimate(sim.t, sim.measured, sim.input, a=A, b=B, exact=True, **kw)
    fast = algobs.estimate(sim.t, sim.measured, sim.input, a=A, b=B, **kw)
    for g, name in zip(got, ("velocity", "acceleration", "disturbance")):
        np.testing.assert_array_equal(g, getattr(exact, name))
        assert_close_to_cli(g, getattr(fast, name), name, acc_scale(exact.to_dict(), name))
    assert obs.rows == len(sim.t)


def test_update_on_a_jittered_log_equals_estimate(log):
    sim, t = log
    obs = algobs.FiniteMemoryObserver(a=A, b=B, window=0.1)
    got = loop(obs, t, sim.measured, sim.input)
    want = algobs.estimate(t, sim.measured, sim.input, a=A, b=B)
    np.testing.assert_array_equal(got[0], want.velocity)


def test_none_until_ready_then_estimates_and_reset(log):
    sim, _ = log
    obs = algobs.FiniteMemoryObserver(a=A, b=B, window=0.1)
    out = [obs.update(sim.t[k], sim.measured[k], sim.input[k]) for k in range(200)]
    first = next(k for k, e in enumerate(out) if e is not None)
    assert first == 100 and all(e is None for e in out[:first])
    assert abs(out[-1].velocity - sim.omega[199]) < 0.05
    obs.reset()
    assert obs.rows == 0
    assert obs.update(sim.t[300], sim.measured[300], sim.input[300]) is None
    again = [obs.update(sim.t[k], sim.measured[k], sim.input[k]) for k in range(301, 420)]
    assert again[99] is not None


@pytest.mark.parametrize("cls,kw", [
    (algobs.GrowingWindowObserver, {"window": math.inf}),
    (algobs.AlgebraicObserver, {"estimator": "algebraic"}),
    (algobs.BackwardDifference, {"estimator": "backward-difference"}),
])
def test_other_streaming_estimators_equal_estimate(log, cls, kw):
    sim, _ = log
    got = loop(cls(a=A, b=B), sim.t, sim.measured, sim.input)
    want = algobs.estimate(sim.t, sim.measured, sim.input, a=A, b=B, **kw)
    np.testing.assert_array_equal(got[0], want.velocity)
    np.testing.assert_array_equal(got[1], want.acceleration)

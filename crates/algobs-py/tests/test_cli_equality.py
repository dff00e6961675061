"""algobs.estimate and algobs.identify give the CLI's numbers."""

import json

import numpy as np
import pytest

import algobs
from conftest import (EMPS, EMPS_GAIN, acc_scale, assert_close_to_cli, assert_same_numbers, read_cli_estimates,
                      run_cli, write_csv)

A, B = 61.14, 15.14

CASES = [
    ([], {}),
    (["--input-model", "hold"], {"input_model": "hold"}),
    (["--window", "0.05"], {"window": 0.05}),
    (["--window", "inf"], {"window": float("inf")}),
    (["--mu", "2", "--direction-threshold", "0.01"], {"mu": 2.0, "direction_threshold": 0.01}),
    (["--estimator", "algebraic"], {"estimator": "algebraic"}),
    (["--estimator", "backward-difference"], {"estimator": "backward-difference"}),
    (["--position-scale", "0.5", "--input-scale", "2", "--time-scale", "1"],
     {"position_scale": 0.5, "input_scale": 2.0, "time_scale": 1.0}),
    (["--precision", "f32", "--window", "0.05"], {"precision": "f32", "window": 0.05}),
    (["--mu", "2", "--detect-steps", "--window", "0.05"], {"mu": 2.0, "detect_steps": True, "window": 0.05}),
    (["--two-sided", "--mu", "2"], {"two_sided": True, "mu": 2.0}),
    (["--window", "auto", "--mu", "2"], {"window": "auto", "mu": 2.0}),
    (["--window", "auto", "--startup", "0.1"], {"window": "auto", "startup": 0.1}),
    # a centred window may be up to twice the log (6 s here)
    (["--two-sided", "--window", "9"], {"two_sided": True, "window": 9.0}),
]


@pytest.mark.parametrize("kw,says", [
    ({"precision": "f32", "window": float("inf")}, 'precision="f32" runs only'),
    ({"detect_steps": True, "estimator": "algebraic"}, "detect_steps runs only"),
    ({"two_sided": True, "window": float("inf")}, "two_sided runs"),
    ({"two_sided": True, "window": 12.5}, "twice the log"),
    ({"window": 6.5}, "longer than the log"),
    ({"precision": "f16"}, 'precision="f16"'),
    ({"step_threshold": 30.0}, "detect_steps=True"),
    ({"window": "automatic"}, "window='automatic'"),
    ({"window": "auto", "precision": "f32"}, "chooses the finite-memory"),
])
def test_the_cli_options_refused_as_by_the_cli(noisy_log, kw, says):
    sim, _ = noisy_log
    with pytest.raises(ValueError, match=says):
        algobs.estimate(sim.t, sim.measured, sim.input, a=A, b=B, **kw)


@pytest.mark.parametrize("flags,kw", CASES, ids=[" ".join(c[0]) or "default" for c in CASES])
def test_estimate_equals_the_cli(cli, noisy_log, tmp_path, flags, kw):
    sim, path = noisy_log
    out = tmp_path / "est.csv"
    run_cli(cli, "estimate", "--input", path, "--a", A, "--b", B, *flags, "--output", out)
    want = read_cli_estimates(out)
    t, x, u = algobs.read_log(path)
    exact = algobs.estimate(t, x, u, a=A, b=B, exact=True, **kw)
    fast = algobs.estimate(sim.t, sim.measured, sim.input, a=A, b=B, **kw)
    for r in (exact, fast):
        np.testing.assert_array_equal(r.ready, want["ready"])
        assert r.ready.sum() > 0.9 * len(r)
    for name in ("velocity", "acceleration", "disturbance"):
        # The CLI's own path: bit for bit.
        np.testing.assert_array_equal(getattr(exact, name), want[name], err_msg=name)
        # The default (batch form where the log allows it): to 1e-9.
        assert_close_to_cli(getattr(fast, name), want[name], name, acc_scale(want, name))


def test_estimate_on_a_jittered_log_equals_the_cli(cli, tmp_path):
    rng = np.random.default_rng(3)
    sim = algobs.simulate(duration=3.0, noise=1e-3, seed=2, sine_frequency=1.0, amplitude=2.0)
    # Drop 5 % of the samples: uneven steps (the observer is exact on the rows' own times).
    keep = np.ones(len(sim.t), bool)
    keep[rng.choice(np.arange(1, len(sim.t)), size=len(sim.t) // 20, replace=False)] = False
    keep[:3] = True
    t, x, u = sim.t[keep], sim.measured[keep], sim.input[keep]
    path = write_csv(tmp_path / "dropped.csv", t, x, u)
    out = tmp_path / "est.csv"
    run_cli(cli, "estimate", "--input", path, "--a", A, "--b", B, "--output", out)
    want = read_cli_estimates(out)
    r = algobs.estimate(t, x, u, a=A, b=B)
    np.testing.assert_array_equal(r.ready, want["ready"])
    for name in ("velocity", "acceleration", "disturbance"):
        assert_close_to_cli(getattr(r, name), want[name], name, acc_scale(want, name))


def test_restart_on_bad_samples_equals_the_cli(cli, noisy_log, tmp_path):
    sim, _ = noisy_log
    x = sim.measured.copy()
    x[1500] = np.nan
    t = sim.t.copy()
    t[3000:] += 0.2  # a gap
    path = tmp_path / "bad.csv"
    with open(path, "w") as f:
        f.write("t,position,input\n")
        for row in zip(t.tolist(), x.tolist(), sim.input.tolist()):
            f.write("%r,%s,%r\n" % (row[0], "NaN" if np.isnan(row[1]) else repr(row[1]), row[2]))
    out = tmp_path / "est.csv"
    run_cli(cli, "estimate", "--input", path, "--a", A, "--b", B, "--on-bad-sample", "restart", "--output", out)
    want = read_cli_estimates(out)
    with pytest.warns(algobs.AlgobsWarning, match="indices 1501, 3000"):
        r = algobs.estimate(t, x, sim.input, a=A, b=B, on_bad_sample="restart")
    np.testing.assert_array_equal(r.restarted, want["restarted"] == 1.0)
    np.testing.assert_array_equal(r.ready, want["ready"])
    np.testing.assert_array_equal(r.velocity, want["velocity"])


def test_identify_equals_the_cli(cli, noisy_log):
    sim, path = noisy_log
    want = json.loads(run_cli(cli, "identify", "--input", path, "--gain", 2.5, "--json").stdout)
    got = algobs.identify(sim.t, sim.measured, sim.input, gain=2.5)
    assert got.to_dict() == want
    assert abs(got.a / A - 1) < 0.02 and abs(got.b / B - 1) < 0.05
    assert abs(got.coulomb - 2.0) < 0.1
    assert got.physical["inertia"] == pytest.approx(2.5 / got.a)
    assert set(got.per_direction) >= {"a", "b_forward", "b_backward", "coulomb_forward", "coulomb_backward", "std"}
    assert got.a_std > 0 and got.std["b"] == got.b_std


def test_identify_emps_inertia_within_5_percent(cli):
    if not EMPS.exists():
        pytest.skip(f"the EMPS data is absent ({EMPS})")
    log = algobs.read_log(EMPS, time_col="t", position_col="qm", input_col="vir")
    m = algobs.identify(log.t, log.position, log.input, input_model="hold", gain=EMPS_GAIN)
    assert abs(m.physical["inertia"] / 95.11 - 1) < 0.05, m.physical
    want = json.loads(run_cli(cli, "identify", "--input", EMPS, "--time-col", "t", "--position-col", "qm",
                              "--input-col", "vir", "--input-model", "hold", "--gain", EMPS_GAIN, "--json").stdout)
    assert_same_numbers(m.to_dict(), want)


def test_the_chosen_window_is_said(noisy_log):
    sim, _ = noisy_log
    args = (sim.t, sim.measured, sim.input)
    auto = algobs.estimate(*args, a=A, b=B, window="auto")
    assert auto.ready[50:].all()
    # Near the truth's best of a few fixed windows growing from the same start-up (reversals
    # without mu: the friction's switch is left to the window).
    late = sim.t >= 0.3

    def rms(r):
        return float(np.sqrt(np.mean((r.velocity[late] - sim.omega[late]) ** 2)))

    best = min(rms(algobs.estimate(*args, a=A, b=B, window=w, startup=0.05))
               for w in (0.02, 0.05, 0.1, 0.2, 0.4, 0.8))
    assert rms(auto) <= 1.2 * best, (auto.window, rms(auto), best)
    # Given back, the chosen window (growing from the same start-up) gives the same numbers.
    again = algobs.estimate(*args, a=A, b=B, window=auto.window, startup=0.05)
    np.testing.assert_array_equal(again.velocity, auto.velocity)
    # two_sided without a window chooses one; with one given, it is used.
    assert algobs.estimate(*args, a=A, b=B, two_sided=True).window == \
        algobs.estimate(*args, a=A, b=B, two_sided=True, window="auto").window
    assert algobs.estimate(*args, a=A, b=B, two_sided=True, window=0.2).window == 0.2
    assert algobs.estimate(*args, a=A, b=B, estimator="algebraic").window is None

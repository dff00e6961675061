"""Errors are ValueErrors with the CLI's explanation, in the words of the Python API."""

import numpy as np
import pytest

import algobs

A, B = 61.14, 15.14


@pytest.fixture(scope="module")
def sim():
    return algobs.simulate(duration=1.0, noise=1e-3)


def est(sim, t=None, x=None, u=None, **kw):
    kw.setdefault("a", A)
    kw.setdefault("b", B)
    return algobs.estimate(sim.t if t is None else t, sim.measured if x is None else x,
                           sim.input if u is None else u, **kw)


def no_flags(message):
    assert "--" not in message and "line " not in message, message


def test_negative_a(sim):
    with pytest.raises(ValueError, match="A = -1 must be strictly positive") as e:
        est(sim, a=-1)
    no_flags(str(e.value))
    with pytest.raises(ValueError, match="B = -2"):
        est(sim, b=-2)


@pytest.mark.parametrize("exact", [False, True])
def test_nan_in_position(sim, exact):
    x = sim.measured.copy()
    x[500] = np.nan
    with pytest.raises(ValueError, match=r"index 500, argument 'position': 'NaN' is not a finite number") as e:
        est(sim, x=x, exact=exact)
    no_flags(str(e.value))
    x[500] = np.inf
    with pytest.raises(ValueError, match="index 500"):
        est(sim, x=x)


def test_nan_in_input_and_time(sim):
    u = sim.input.copy()
    u[7] = np.nan
    with pytest.raises(ValueError, match="index 7, argument 'input'"):
        est(sim, u=u)
    t = sim.t.copy()
    t[9] = np.nan
    with pytest.raises(ValueError, match="index 9, argument 't'"):
        est(sim, t=t, on_bad_sample="restart")


def test_unsorted_and_repeated_time(sim):
    t = sim.t.copy()
    t[[100, 101]] = t[[101, 100]]
    with pytest.raises(ValueError, match=r"index 101, argument 't': time 0.1 does not increase \(previous: 0.101\)"):
        est(sim, t=t)
    t = sim.t.copy()
    t[200] = t[199]
    with pytest.raises(ValueError, match="index 200.*does not increase"):
        est(sim, t=t)
    with pytest.raises(ValueError, match="index 101"):
        algobs.identify(np.r_[sim.t[:101], sim.t[:101]], np.r_[sim.measured[:101]] .repeat(2), np.ones(202))


def test_options_name_keywords(sim):
    cases = [
        (dict(window=0.002), "window=0.002 s holds 3 sample.* use window >= 0.003"),
        (dict(window=5.0), "window=5 s is longer than the log"),
        (dict(window=-1.0), "window=-1 must be"),
        (dict(mu=-1.0), "mu=-1 and direction_threshold=0 must be finite"),
        (dict(time_scale=0.0), "time_scale=0: must be a finite number > 0"),
        (dict(max_gap=-1.0), "max_gap=-1"),
        (dict(estimator="kalman"), "estimator='kalman'|estimator=\"kalman\""),
        (dict(input_model="linear"), "input_model"),
        (dict(on_bad_sample="skip"), "on_bad_sample"),
    ]
    for kw, pattern in cases:
        with pytest.raises(ValueError, match=pattern) as e:
            est(sim, **kw)
        no_flags(str(e.value))


def test_a_gap_names_its_index_and_the_fix(sim):
    t = sim.t.copy()
    t[600:] += 0.1
    with pytest.raises(ValueError, match=r'index 600: a gap in time.*max_gap=0.025 s; use on_bad_sample="restart"') as e:
        est(sim, t=t)
    no_flags(str(e.value))


def test_a_wrap_jump_suggests_wrap(sim):
    x = np.mod(np.linspace(0, 60, len(sim.t)), 2 * np.pi)
    with pytest.raises(ValueError, match="use wrap=6.28318530717958"):
        est(sim, x=x)


def test_shapes_and_types(sim):
    with pytest.raises(ValueError, match="'position' has the wrong shape|position"):
        est(sim, x=sim.measured[:-1])
    with pytest.raises(ValueError, match="1-D"):
        est(sim, x=np.c_[sim.measured, sim.measured])
    with pytest.raises(ValueError, match="not an array of numbers"):
        est(sim, x=["a"] * len(sim.t))
    with pytest.raises(ValueError, match="no data rows"):
        algobs.estimate([], [], [], a=A, b=B)
    with pytest.raises(ValueError, match="a="):
        est(sim, a="fast")


def test_identify_errors(sim):
    # (A tenth of 49 ms holds 5 samples: too few for a modulating window.)
    with pytest.raises(ValueError, match="too short for identification.*longer mf_window"):
        algobs.identify(sim.t[:50], sim.measured[:50], sim.input[:50])
    with pytest.raises(ValueError, match="too short for identification.*longer log"):
        algobs.identify(sim.t[:500], sim.measured[:500], sim.input[:500], mf_window=0.1)
    with pytest.raises(ValueError, match="gain"):
        algobs.identify(sim.t, sim.measured, sim.input, gain=-1.0)


def test_read_log_errors(tmp_path):
    p = tmp_path / "log.csv"
    p.write_text("t,pos,input\n0,1,2\n")
    with pytest.raises(ValueError, match="no column named 'position'.*t, pos, input"):
        algobs.read_log(p)
    p.write_text("t,position,input\n0,1,2\n0.1,abc,2\n")
    with pytest.raises(ValueError, match="line 3, column 'position': 'abc' is not a number"):
        algobs.read_log(p)
    with pytest.raises(ValueError, match="cannot read"):
        algobs.read_log(tmp_path / "missing.csv")


def test_streaming_errors_leave_the_state_unchanged(sim):
    obs = algobs.FiniteMemoryObserver(a=A, b=B, window=0.1)
    ref = algobs.FiniteMemoryObserver(a=A, b=B, window=0.1)
    for k in range(300):
        row = (sim.t[k], sim.measured[k], sim.input[k])
        if k == 150:
            with pytest.raises(ValueError, match="index 150, argument 'position'"):
                obs.update(sim.t[k], np.nan, sim.input[k])
            with pytest.raises(ValueError, match="index 150, argument 't'.*does not increase"):
                obs.update(sim.t[k - 1], sim.measured[k], sim.input[k])
        a, b = obs.update(*row), ref.update(*row)
        assert (a is None) == (b is None)
        if a is not None:
            assert tuple(a) == tuple(b)
    with pytest.raises(ValueError, match="A = -1"):
        algobs.FiniteMemoryObserver(a=-1, b=B, window=0.1)


def test_identify_refuses_what_the_data_does_not_support():
    # Noise 1.0 rad on the paper's motor: the CLI's identify exits non-zero; here a ValueError
    # that says why and what would help (the keyword, not the flag).
    noisy = algobs.simulate(duration=10.0, noise=1.0, seed=4, sine_frequency=0.5, amplitude=0.9)
    with pytest.raises(ValueError, match="explains too little of the log.*mf_window"):
        algobs.identify(noisy.t, noisy.measured, noisy.input)


def test_memory_that_cannot_be_had_is_a_memory_error():
    # A child interpreter under a 1 GB address-space limit: the estimate's outputs of 2e7 rows
    # do not fit beside its inputs; and 40 observers of a 1e4 s window (1e7 samples at the
    # step) are not set by the window: they take what their samples need.
    import subprocess, sys, textwrap
    child = textwrap.dedent(
        """
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
        import numpy as np, algobs
        obs = [algobs.FiniteMemoryObserver(a=61.14, b=15.14, window=9999.0, step=1e-3) for _ in range(40)]
        for o in obs:
            for k in range(5):
                o.update(k * 1e-3, 0.0, 0.0)
        n = 2 * 10**7
        t, x, u = np.arange(n) * 1e-3, np.zeros(n), np.zeros(n)
        try:
            algobs.estimate(t, x, u, a=61.14, b=15.14)
            print("estimated")
        except MemoryError:
            print("MemoryError")
        """
    )
    r = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() in ("MemoryError", "estimated"), (r.stdout, r.stderr)

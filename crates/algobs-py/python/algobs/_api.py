"""The implementation of the ``algobs`` package (its public names are re-exported there)."""

from __future__ import annotations

import json
import math
import warnings
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _algobs

#: The paper's motor: input gain A (rad/(V s^2)), viscous coefficient B (1/s), Coulomb mu.
PAPER_A = 61.14
PAPER_B = 15.14
PAPER_MU = 2.0


class AlgobsWarning(UserWarning):
    """A warning of the CLI (integer positions without ``position_scale``, time that looks
    like milliseconds, the restarts under ``on_bad_sample="restart"``)."""


def _warn(messages, stacklevel: int = 3) -> None:
    for m in messages:
        warnings.warn(m, AlgobsWarning, stacklevel=stacklevel)


def _column(x: Any, name: str) -> np.ndarray:
    """Any 1-D array-like (numpy, list, pandas or polars Series) as contiguous float64."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        to_numpy = getattr(x, "to_numpy", None)
        if to_numpy is None:
            raise ValueError(f"{name}: not an array of numbers") from None
        try:
            a = np.asarray(to_numpy(dtype=np.float64, na_value=np.nan), dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: not an array of numbers") from None
    if a.ndim != 1:
        raise ValueError(f"{name}: must be a 1-D array, got shape {a.shape}")
    return np.ascontiguousarray(a)


def _number(x: Any, name: str) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={x!r}: must be a number") from None


def _optional(x: Any, name: str) -> Optional[float]:
    return None if x is None else _number(x, name)


def _spec(a, b, estimator, window, mu, input_model, direction_threshold, startup) -> _algobs.Spec:
    """The estimator's arguments, checked, for the native layer."""
    return {
        "a": _number(a, "a"),
        "b": _number(b, "b"),
        "estimator": str(estimator),
        "window": _number(window, "window"),
        "mu": _optional(mu, "mu"),
        "input_model": str(input_model),
        "direction_threshold": _number(direction_threshold, "direction_threshold"),
        "startup": _optional(startup, "startup"),
    }


def _prep(time_scale, position_scale, input_scale, wrap, max_gap, on_bad_sample) -> _algobs.Prep:
    """The preprocessing arguments, checked, for the native layer."""
    return {
        "time_scale": _optional(time_scale, "time_scale"),
        "position_scale": _optional(position_scale, "position_scale"),
        "input_scale": _optional(input_scale, "input_scale"),
        "wrap": _optional(wrap, "wrap"),
        "max_gap": _optional(max_gap, "max_gap"),
        "on_bad_sample": str(on_bad_sample),
    }


class EstimateResult:
    """The estimates of :func:`estimate`, one entry per input row.

    Attributes (numpy arrays as long as the input):
        velocity, acceleration, disturbance: float64, NaN where ``ready`` is False
            (the start-up, restarts, bad rows); ``disturbance`` is the estimated ``Gamma``
            (friction and offset, in acceleration units), NaN for estimators without one.
        ready: bool, the row has an estimate (the CLI's ``ready`` column).
        restarted: bool, the row is bad or the estimators restarted there (the CLI's
            ``restarted`` column under ``on_bad_sample="restart"``).
        warnings: list of the warnings raised (also issued as :class:`AlgobsWarning`).
        window: the finite-memory window used (s; with ``window="auto"`` the one chosen),
            None for the other estimators.
    """

    __slots__ = ("velocity", "acceleration", "disturbance", "ready", "restarted", "warnings", "window")

    def __init__(self, velocity, acceleration, disturbance, ready, restarted, warnings=(), window=None):
        self.velocity = velocity
        self.acceleration = acceleration
        self.disturbance = disturbance
        self.ready = ready
        self.restarted = restarted
        self.warnings = list(warnings)
        self.window = window

    def __len__(self) -> int:
        return len(self.velocity)

    def to_dict(self) -> Dict[str, np.ndarray]:
        """The columns as a dict of numpy arrays (the CLI's output columns after ``input``)."""
        return {
            "velocity": self.velocity,
            "acceleration": self.acceleration,
            "ready": self.ready,
            "disturbance": self.disturbance,
            "restarted": self.restarted,
        }

    def __repr__(self) -> str:
        n = len(self)
        r = int(np.count_nonzero(self.ready))
        return f"EstimateResult({n} rows, {r} with an estimate)"


_ESTIMATE_DOC_OPTIONS = """
    Options (the CLI's ``estimate`` flags, as keywords):
        a, b: the model ``theta'' + B theta' + Gamma = A V`` (A > 0, B >= 0), in the units of
            the position and input after their scales (rad and V for the paper's motor:
            a=61.14, b=15.14).
        estimator: ``"finite-memory"`` (default; the sliding-window observer, exact on the
            rows' own time stamps, minimum variance), ``"algebraic"`` (the paper's observer),
            ``"backward-difference"`` (Simulink's Derivative block).
        window: the finite-memory window in seconds (default 0.1, and ``"auto"`` with
            ``two_sided``); ``float("inf")`` is the growing-window observer (all data since
            the last reversal); ``"auto"`` the window of least predicted velocity error on
            this log (the CLI's ``--window auto``; the result's ``window`` says which), the
            causal one growing from ``startup`` (default 0.05 s).
        startup: the algebraic observer's start-up (s, default 0.05); for a finite window, the
            span from which the finite-memory observer reports, its window growing into the
            full one (default: the window itself).
        mu: Coulomb coefficient of the finite-memory observer's friction-switch model at
            reversals; ``None`` (default) leaves friction to the constant disturbance, as the
            CLI without ``--mu``.
        input_model: ``"smooth"`` (a sampled smooth input) or ``"hold"`` (row k's input was
            output at ``t[k]`` and held until ``t[k+1]``, as from a digital controller).
        direction_threshold: velocity below which the motor counts as at rest (with mu).
        time_scale, position_scale, input_scale: the log's value times the scale is in the
            model's unit (e.g. time_scale=1e-3 for milliseconds).
        wrap: the position is a counter modulo this period (in the log's unit), unwrapped.
        max_gap: a longer step (s) is a gap (default a quarter of the window, at least two
            first steps).
        on_bad_sample: ``"error"`` (default: a NaN or a gap raises ValueError) or
            ``"restart"`` (the estimators restart after it; see ``restarted``).
        exact: True runs every row through the CLI's per-sample path, so the numbers are
            the CLI's bit for bit. False (default) uses the observer's batch form where the
            log allows it (finite-memory with a finite window, no ``mu``, uniform steps, every
            value finite, no gap, no ``wrap``), about 5 times faster and equal to the
            per-sample path to rounding (about 1e-10; held to the CLI to 1e-9 by the tests);
            the first rows still go through the per-sample path (warnings, checks), and any
            other log takes it whole.
"""


def estimate(
    t,
    position,
    input,
    *,
    a: float,
    b: float,
    estimator: str = "finite-memory",
    window: Union[float, str, None] = None,
    mu: Optional[float] = None,
    input_model: str = "smooth",
    direction_threshold: float = 0.0,
    startup: Optional[float] = None,
    time_scale: Optional[float] = None,
    position_scale: Optional[float] = None,
    input_scale: Optional[float] = None,
    wrap: Optional[float] = None,
    max_gap: Optional[float] = None,
    on_bad_sample: str = "error",
    exact: bool = False,
    precision: str = "f64",
    detect_steps: bool = False,
    step_threshold: Optional[float] = None,
    min_step: float = 0.0,
    two_sided: bool = False,
) -> EstimateResult:
    """Velocity, acceleration and disturbance of a motor from its log (``algobs estimate``).

    ``t`` (seconds, strictly increasing, any spacing), ``position`` and ``input`` are 1-D
    array-likes of one length (numpy arrays, lists, pandas or polars Series). The numbers
    are ``algobs estimate``'s on a log of the same numbers: with ``exact=True`` every row goes
    through the CLI's per-sample path (bit for bit); by default the observer's batch form
    serves where the log allows it (equal to 1e-9, about 5 times faster; see ``exact``). The
    GIL is released while it runs.

    Returns an :class:`EstimateResult` (numpy arrays ``velocity``, ``acceleration``,
    ``disturbance``, ``ready``, ``restarted``).

    ``precision="f32"`` runs the single-precision core on the rows' steps and increments (what
    a microcontroller computes); ``detect_steps=True`` follows unmodelled load steps
    (``step_threshold``, ``min_step``); ``two_sided=True`` is the centred estimate of a
    recorded log (every row gets one). These take the CLI's per-sample path.

    Raises ValueError with the CLI's explanation (a 0-based index for the row, the keyword
    for the flag): a model out of range (``a=-1``), a NaN or infinite value, a time that does
    not increase, a gap, a wrap jump, a window too short for the step or longer than the log.
    """
    fm = str(estimator).replace("_", "-") == "finite-memory"
    if isinstance(window, str):
        if window != "auto":
            raise ValueError(f"window={window!r}: a number of seconds, float('inf') or \"auto\"")
        auto = True
    else:
        auto = window is None and bool(two_sided) and fm
    given = 0.1 if window is None or auto else window
    args = (
        _column(t, "t"),
        _column(position, "position"),
        _column(input, "input"),
        _spec(a, b, estimator, given, mu, input_model, direction_threshold, startup),
        _prep(time_scale, position_scale, input_scale, wrap, max_gap, on_bad_sample),
        bool(exact),
        str(precision),
        bool(detect_steps),
        _optional(step_threshold, "step_threshold"),
        _number(min_step, "min_step"),
        bool(two_sided),
        auto,
    )
    (v, acc, d, ready, restarted), warns, chosen = _algobs.estimate(*args)
    _warn(warns)
    used = chosen if chosen is not None else (float(given) if fm else None)
    return EstimateResult(v, acc, d, ready, restarted, warns, used)


estimate.__doc__ = (estimate.__doc__ or "") + _ESTIMATE_DOC_OPTIONS


def estimate_frame(
    df,
    *,
    time: str = "t",
    position: str = "position",
    input: str = "input",
    **options,
):
    """:func:`estimate` on a pandas or polars DataFrame's columns ``time``, ``position`` and
    ``input``; returns a frame of the same kind with the CLI's output columns ``t``,
    ``position``, ``input``, ``velocity``, ``acceleration``, ``ready``, ``disturbance`` (and
    ``restarted`` under ``on_bad_sample="restart"``). ``options`` are :func:`estimate`'s
    keywords (``a`` and ``b`` required)."""
    for c in (time, position, input):
        if c not in df.columns:
            raise ValueError(f"no column named {c!r}; the columns are: {', '.join(map(str, df.columns))}")
    t, x, u = df[time], df[position], df[input]
    r = estimate(t, x, u, **options)
    cols = {
        "t": _column(t, "t"),
        "position": _column(x, "position"),
        "input": _column(u, "input"),
        "velocity": r.velocity,
        "acceleration": r.acceleration,
        "ready": r.ready,
        "disturbance": r.disturbance,
    }
    if options.get("on_bad_sample", "error") == "restart":
        cols["restarted"] = r.restarted
    module = type(df).__module__.split(".")[0]
    if module == "polars":
        import polars as pl

        return pl.DataFrame(cols)
    import pandas as pd

    return pd.DataFrame(cols, index=getattr(df, "index", None))


class Identification:
    """The model identified by :func:`identify` (``algobs identify``): ``theta'' + B theta' +
    coulomb sign(theta') + offset = A V``, from modulating functions.

    Attributes:
        a, b, coulomb, offset: the parameters (A in rad/(V s^2), B in 1/s, Coulomb and offset
            in rad/s^2 for the position in rad and the input in V); ``coulomb`` and ``offset``
            are None when the data turns one way only (then ``coulomb_plus_offset`` is set).
        a_std, b_std, coulomb_std, offset_std: their standard deviations (``std`` as a dict).
        per_direction: dict ``a``, ``b_forward``, ``b_backward``, ``coulomb_forward``,
            ``coulomb_backward`` (and ``std``, the same keys), or None.
        physical, physical_std: with ``gain``, dicts ``inertia``, ``viscous``, ``coulomb``,
            ``offset`` (force or torque per unit of input times the model's), else None.
        relative_residual (0 is exact), residual_rms, windows, direction_fractions, note,
        units, warnings.
    """

    def __init__(self, data: Dict[str, Any], warnings=()):
        self._data = data
        std = data["std"]
        self.a = data["A"]
        self.b = data["B"]
        self.coulomb = data["coulomb"]
        self.offset = data["offset"]
        self.coulomb_plus_offset = data.get("coulomb_plus_offset")
        self.std = {"a": std["A"], "b": std["B"], "coulomb": std["coulomb"], "offset": std["offset"]}
        self.a_std, self.b_std = std["A"], std["B"]
        self.coulomb_std, self.offset_std = std["coulomb"], std["offset"]
        pd = data.get("per_direction")
        if pd is not None:
            keys = [("a", "A"), ("b_forward", "B_forward"), ("b_backward", "B_backward"),
                    ("coulomb_forward", "coulomb_forward"), ("coulomb_backward", "coulomb_backward")]
            self.per_direction = {k: pd[j] for k, j in keys}
            self.per_direction["std"] = {k: pd["std"][j] for k, j in keys}
        else:
            self.per_direction = None
        self.physical = data.get("physical")
        self.physical_std = data.get("physical_std")
        self.gain = data.get("gain")
        self.relative_residual = data["relative_residual"]
        self.residual_rms = data["residual_rms"]
        self.windows = data["windows"]
        self.direction_fractions = data["direction_fractions"]
        self.note = data.get("note")
        self.units = data["units"]
        self.warnings = list(warnings)

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's ``identify --json`` object (keys ``A``, ``B``, ``coulomb``, ``offset``,
        ``std``, ``per_direction``, ``physical``, ...), as a new dict."""
        return json.loads(json.dumps(self._data))

    def __repr__(self) -> str:
        def f(x):
            return "None" if x is None else f"{x:.6g}"

        s = f"Identification(a={f(self.a)}, b={f(self.b)}, coulomb={f(self.coulomb)}, offset={f(self.offset)}"
        if self.physical:
            s += f", inertia={f(self.physical['inertia'])}"
        return s + ")"


def identify(
    t,
    position,
    input,
    *,
    gain: Optional[float] = None,
    mf_window: Optional[float] = None,
    input_model: str = "smooth",
    time_scale: Optional[float] = None,
    position_scale: Optional[float] = None,
    input_scale: Optional[float] = None,
    wrap: Optional[float] = None,
    max_gap: Optional[float] = None,
    on_bad_sample: str = "error",
) -> Identification:
    """Identify A, B, Coulomb friction and offset from a log (``algobs identify``).

    ``t``, ``position``, ``input``: 1-D array-likes of one length, as for :func:`estimate`,
    with the same preprocessing options (``time_scale``, ``position_scale``,
    ``input_scale``, ``wrap``, ``max_gap``, ``on_bad_sample``). ``gain``: force or torque per
    unit of input; with it the result has ``physical`` (inertia, viscous, Coulomb, offset).
    ``mf_window``: length of each modulating window (s); by default 0.5 s, or a tenth of the
    log where that is shorter (as the CLI). ``input_model``: ``"smooth"`` or
    ``"hold"`` (a digital controller's held output, as in the EMPS benchmark).

    Returns an :class:`Identification`. Raises ValueError as the CLI fails (a log too short
    for the windows, data that does not excite the motor, bad values). The GIL is released
    while it runs.
    """
    args = (
        _column(t, "t"),
        _column(position, "position"),
        _column(input, "input"),
        _optional(gain, "gain"),
        _optional(mf_window, "mf_window"),
        str(input_model),
        _prep(time_scale, position_scale, input_scale, wrap, max_gap, on_bad_sample),
    )
    text, warns = _algobs.identify(*args)
    _warn(warns)
    return Identification(json.loads(text), warns)


class Log:
    """A log read by :func:`read_log`: numpy float64 arrays ``t``, ``position``, ``input``
    (the file's values; NaN only for bad samples under ``on_bad_sample="restart"``)."""

    __slots__ = ("t", "position", "input", "path")

    def __init__(self, t, position, input, path=None):
        self.t, self.position, self.input, self.path = t, position, input, path

    def __len__(self) -> int:
        return len(self.t)

    def to_dict(self) -> Dict[str, np.ndarray]:
        """``{"t": ..., "position": ..., "input": ...}``."""
        return {"t": self.t, "position": self.position, "input": self.input}

    def __iter__(self):
        return iter((self.t, self.position, self.input))

    def __repr__(self) -> str:
        return f"Log({len(self)} rows from {self.path!r})"


def read_log(
    path,
    *,
    time_col: str = "t",
    position_col: str = "position",
    input_col: str = "input",
    delimiter: Optional[str] = None,
    on_bad_sample: str = "error",
    input_model: str = "smooth",
) -> Log:
    """Read a motor log with the CLI's reader: a CSV file with a header (``,``, ``;`` or tab,
    told from the header, or ``delimiter``; ``#`` lines skipped, names matched in any case),
    a MATLAB level-5 MAT-file (``-v6``/``-v7``; a struct's field as ``s.t``, a matrix's
    column as ``data:2``), an MCAP file of ROS 2 messages (columns ``TOPIC.FIELD``, e.g.
    ``/joint_states.position[motor]``), a WPILib DataLog (columns are entries) or a Parquet
    file; where position and input are separate streams, the input is aligned to the
    position's stamps by ``input_model`` (``"hold"``: the last input at or before each stamp;
    ``"smooth"``: interpolated). Raises ValueError naming the file, the line and the column for a
    bad log (a missing column, text, NaN, unsorted time, ...). Returns a :class:`Log`
    (iterable as ``t, position, input = read_log(...)``)."""
    import os

    t, x, u = _algobs.read_log(
        os.fspath(path), str(time_col), str(position_col), str(input_col), delimiter, str(on_bad_sample),
        str(input_model),
    )
    return Log(t, x, u, os.fspath(path))


class Simulation:
    """A simulated run of :func:`simulate`: numpy arrays ``t``, ``theta`` (true position),
    ``omega`` (true velocity), ``alpha`` (true acceleration), ``input`` (applied voltage),
    ``measured`` (``theta`` plus noise: what a sensor gives)."""

    __slots__ = ("t", "theta", "omega", "alpha", "input", "measured")

    def __init__(self, t, theta, omega, alpha, input, measured):
        self.t, self.theta, self.omega = t, theta, omega
        self.alpha, self.input, self.measured = alpha, input, measured

    def __len__(self) -> int:
        return len(self.t)

    def to_dict(self) -> Dict[str, np.ndarray]:
        """The arrays by name."""
        return {k: getattr(self, k) for k in self.__slots__}

    def to_csv(self, path, truth: bool = False) -> None:
        """Write the run as a log, ``t,position,input`` (the measured position), as
        ``algobs simulate`` writes one, so that ``algobs estimate --input PATH`` and
        :func:`read_log` read it with the default column names; ``truth`` adds ``theta``,
        ``velocity`` and ``acceleration``. Numbers in their shortest round-trip form."""
        cols = [self.t, self.measured, self.input]
        header = "t,position,input"
        if truth:
            cols += [self.theta, self.omega, self.alpha]
            header += ",theta,velocity,acceleration"
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(header + "\n")
            for row in zip(*(c.tolist() for c in cols)):
                f.write(",".join(map(repr, row)) + "\n")

    def __repr__(self) -> str:
        return f"Simulation({len(self)} samples over {self.t[-1]:.6g} s)"


def simulate(
    *,
    a: float = PAPER_A,
    b: float = PAPER_B,
    mu: float = PAPER_MU,
    offset: float = 0.0,
    rate: float = 1000.0,
    duration: float = 2.0,
    noise: float = 0.0,
    seed: int = 1,
    initial_position: float = 100.0,
    initial_velocity: float = 0.0,
    amplitude: float = 1.0,
    sine_frequency: Optional[float] = None,
) -> Simulation:
    """Simulate the paper's DC motor in open loop (Dormand-Prince ode5, as ``algobs paper``).

    ``theta'' + B theta' + mu sign(theta') + offset = A V`` with a 10 V amplifier, sampled
    at ``rate`` Hz for ``duration`` s (``round(duration*rate) + 1`` samples from t = 0),
    Gaussian position noise of standard deviation ``noise`` (seeded by ``seed``). The input
    is the paper's ``V = 0.8 + amplitude phi(t)`` (a rest-to-rest Bezier rise over [0, 1] s),
    or ``amplitude sin(2 pi sine_frequency t)`` when ``sine_frequency`` is given (reversals).
    Defaults: the paper's motor (A = 61.14, B = 15.14, mu = 2), theta(0) = 100, 1 kHz, 2 s.
    """
    arrays = _algobs.simulate(
        _number(a, "a"), _number(b, "b"), _number(mu, "mu"), _number(offset, "offset"),
        _number(rate, "rate"), _number(duration, "duration"), _number(noise, "noise"),
        int(seed), _number(initial_position, "initial_position"),
        _number(initial_velocity, "initial_velocity"), _number(amplitude, "amplitude"),
        _optional(sine_frequency, "sine_frequency"),
    )
    return Simulation(*arrays)


class Estimate:
    """One row's estimate from a streaming observer's ``update``: ``velocity``,
    ``acceleration``, ``disturbance`` (NaN for an estimator without one), ``restarted``."""

    __slots__ = ("velocity", "acceleration", "disturbance", "restarted")

    def __init__(self, velocity: float, acceleration: float, disturbance: float, restarted: bool = False):
        self.velocity = velocity
        self.acceleration = acceleration
        self.disturbance = disturbance
        self.restarted = restarted

    def __iter__(self):
        return iter((self.velocity, self.acceleration, self.disturbance))

    def to_dict(self) -> Dict[str, float]:
        return {"velocity": self.velocity, "acceleration": self.acceleration, "disturbance": self.disturbance}

    def __repr__(self) -> str:
        return f"Estimate(velocity={self.velocity!r}, acceleration={self.acceleration!r}, disturbance={self.disturbance!r})"


class _Streaming:
    _estimator = "finite-memory"

    def __init__(self, *, a, b, window=0.1, step=None, mu=None, input_model="smooth",
                 direction_threshold=0.0, startup=None, time_scale=None, position_scale=None,
                 input_scale=None, wrap=None, max_gap=None, on_bad_sample="error"):
        self._native = _algobs.Streamer(
            _spec(a, b, self._estimator, window, mu, input_model, direction_threshold, startup),
            _optional(step, "step"),
            _prep(time_scale, position_scale, input_scale, wrap, max_gap, on_bad_sample),
        )

    def update(self, t: float, position: float, input: float) -> Optional[Estimate]:
        """Feed one row of the log (its time, position and input as the CLI reads a row;
        with ``input_model="hold"`` the row's input is the value output at ``t`` and held
        until the next row, as in ``estimate``). Returns None until the estimator is ready
        (and for a bad row under ``on_bad_sample="restart"``), then an :class:`Estimate`.
        Raises ValueError (the state unchanged) for a NaN, a time that does not increase, a
        gap, a wrap jump, with the row's 0-based index since the start or the last reset."""
        v, acc, d, ready, restarted, warned = self._native.update(float(t), float(position), float(input))
        if warned:
            _warn(warned)
        if not ready:
            return None
        return Estimate(v, acc, d, restarted)

    def reset(self) -> None:
        """Forget every row: the next row starts afresh, as the first row of a log."""
        self._native.reset()

    @property
    def rows(self) -> int:
        """Rows fed since the start or the last reset."""
        return self._native.rows


class FiniteMemoryObserver(_Streaming):
    """The sliding-window (finite-memory) observer, one row at a time, on the CLI's path.

    ``FiniteMemoryObserver(*, a, b, window=0.1, step=None, mu=None, input_model="smooth",
    direction_threshold=0.0, time_scale=None, position_scale=None, input_scale=None,
    wrap=None, max_gap=None, on_bad_sample="error")``. ``step``: the nominal sampling step
    where one is known (it sizes the buffers and checks the window); by default the first
    interval, as ``estimate`` (the estimates use the rows' own times either way, uneven
    steps included). A loop of ``update`` over a log's rows gives the numbers of
    :func:`estimate` on it (with ``step=None``).

    Any thread may create, use or drop an observer. Calls on one observer from two threads at
    once are serialised: each is a whole row, in the order the calls come.
    """

    _estimator = "finite-memory"


class GrowingWindowObserver(_Streaming):
    """The growing-window observer (``estimate(..., window=float("inf"))``), one row at a
    time: all data since the last restart (which happens at each reversal). Same keywords as
    :class:`FiniteMemoryObserver` but no ``window``."""

    _estimator = "finite-memory"

    def __init__(self, **kw):
        kw["window"] = math.inf
        super().__init__(**kw)


class AlgebraicObserver(_Streaming):
    """The paper's algebraic observer (``estimate(..., estimator="algebraic")``), one row at
    a time; ``startup`` (s, default 0.05) before its first estimate."""

    _estimator = "algebraic"


class BackwardDifference(_Streaming):
    """The backward difference (Simulink's Derivative block), one row at a time, as
    ``estimate(..., estimator="backward-difference")``; ``a`` and ``b`` are checked but
    unused."""

    _estimator = "backward-difference"

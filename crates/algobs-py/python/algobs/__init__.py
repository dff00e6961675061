"""algobs: algebraic (non-asymptotic) state estimation of DC motors.

From the measured position ``theta`` and input voltage ``V`` of a motor obeying
``theta'' + B theta' + Gamma = A V``, algobs estimates velocity, acceleration and the
disturbance ``Gamma`` (friction, offset) in finite time, from integrals of the measurements:
no filters, no numerical differentiation, no initial conditions.

This package is the ``algobs`` command line's library (``crates/algobs-io``) behind numpy
arrays: :func:`estimate` runs the very per-sample path of ``algobs estimate``, so its numbers
are the CLI's for a log of the same numbers; :func:`identify` is ``algobs identify``.

    >>> import algobs
    >>> sim = algobs.simulate(duration=10.0, noise=1e-3, sine_frequency=0.5, amplitude=3.0)
    >>> est = algobs.estimate(sim.t, sim.measured, sim.input, a=61.14, b=15.14, mu=2.0)
    >>> est.velocity[-1]                      # rad/s, NaN during the first 0.1 s window
    >>> algobs.identify(sim.t, sim.measured, sim.input).a
    >>> sim.to_csv("log.csv")                 # t,position,input, as `algobs simulate` writes

Functions: :func:`estimate`, :func:`estimate_frame`, :func:`identify`, :func:`read_log`,
:func:`simulate`. Streaming: :class:`FiniteMemoryObserver` (and :class:`GrowingWindowObserver`,
:class:`AlgebraicObserver`, :class:`BackwardDifference`). Errors are :class:`ValueError`
with the CLI's explanation (keyword names for its flags, 0-based indices for its line
numbers); warnings are :class:`AlgobsWarning`.
"""

from ._api import (
    PAPER_A,
    PAPER_B,
    PAPER_MU,
    AlgebraicObserver,
    AlgobsWarning,
    BackwardDifference,
    Estimate,
    EstimateResult,
    FiniteMemoryObserver,
    GrowingWindowObserver,
    Identification,
    Log,
    Simulation,
    estimate,
    estimate_frame,
    identify,
    read_log,
    simulate,
)

__version__ = "0.1.0"

__all__ = [
    "PAPER_A",
    "PAPER_B",
    "PAPER_MU",
    "AlgebraicObserver",
    "AlgobsWarning",
    "BackwardDifference",
    "Estimate",
    "EstimateResult",
    "FiniteMemoryObserver",
    "GrowingWindowObserver",
    "Identification",
    "Log",
    "Simulation",
    "estimate",
    "estimate_frame",
    "identify",
    "read_log",
    "simulate",
]

# (help() and reprs name the package, not the private module.)
for _name in __all__:
    _obj = globals()[_name]
    if getattr(_obj, "__module__", None) == "algobs._api":
        _obj.__module__ = __name__
del _name, _obj

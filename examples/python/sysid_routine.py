"""A SysId routine on a simulated motor, logged by WPILib's own SysIdRoutineLog.

    python examples/python/sysid_routine.py OUT.wpilog [--rate 50] [--counts 2048]

The routine of WPILib's SysIdRoutine: quasistatic ramps of 0.5 V/s forward and reverse for 8 s,
dynamic steps of 6 V forward and reverse for 2 s, each test from rest, 1 s apart with nothing
logged between, at the robot's 50 Hz loop (the simulation clock stepped, so the stamps are the
loop's). The motor is `V = kS sgn(v) + kV v + kA a` with kS 0.25 V, kV 0.15 V s/rad, kA
0.02 V s^2/rad (`theta'' + B theta' + mu sgn(theta') = A V` with A = 1/kA, B = kV/kA,
mu = kS/kA), solved exactly over each loop for the voltage held (and for the stop at rest:
the motor stays at rest while |V| <= kS). The encoder has `--counts` counts a turn; the entries
are SysIdRoutineLog's: `sysid-test-state-arm`, `voltage-arm-arm` (V), `position-arm-arm`
(turns, whole counts), `velocity-arm-arm` (turns/s: the counts' difference over the loop).
Needs robotpy's `wpilib` (pip install wpilib).
"""

import argparse
import math
import os
import shutil
import tempfile
import time

KS, KV, KA = 0.25, 0.15, 0.02
A, B, MU = 1.0 / KA, KV / KA, KS / KA


def advance(theta, omega, volts, h):
    """The motor's exact state after `h` s of the held voltage `volts`: while moving one way,
    omega' = A V - B omega - mu s is linear (omega = w_inf + (omega - w_inf) e^(-B t), theta its
    integral); at rest it stays while |A V| <= mu (Coulomb friction holds it); a stop within
    the step is found exactly (the time where omega reaches 0) and the rest of the step taken
    from rest."""
    while h > 0.0:
        if omega == 0.0:
            if abs(A * volts) <= MU:
                return theta, 0.0
            s = math.copysign(1.0, volts)
        else:
            s = math.copysign(1.0, omega)
        w_inf = (A * volts - MU * s) / B
        if omega != 0.0 and w_inf * s < 0.0:
            # Decelerating towards a stop: omega(t) = 0 at t0 = ln((omega - w_inf)/(-w_inf))/B.
            t0 = math.log((omega - w_inf) / (-w_inf)) / B
            if t0 <= h:
                theta += w_inf * t0 + (omega - w_inf) * (1.0 - math.exp(-B * t0)) / B
                omega, h = 0.0, h - t0
                continue
        e = math.exp(-B * h)
        theta += w_inf * h + (omega - w_inf) * (1.0 - e) / B
        omega = w_inf + (omega - w_inf) * e
        h = 0.0
    return theta, omega


def routine(path, rate=50.0, counts=2048):
    import wpilib
    import wpilib.simulation as sim
    from wpilib.sysid import State, SysIdRoutineLog

    h = 1.0 / rate
    steps = lambda s: int(round(s * rate))
    tests = [
        (State.kQuasistaticForward, lambda t: 0.5 * t, steps(8.0)),
        (State.kQuasistaticReverse, lambda t: -0.5 * t, steps(8.0)),
        (State.kDynamicForward, lambda t: 6.0, steps(2.0)),
        (State.kDynamicReverse, lambda t: -6.0, steps(2.0)),
    ]
    out_dir = tempfile.mkdtemp()
    sim.pauseTiming()
    wpilib.DataLogManager.start(out_dir, "routine.wpilog")
    log = SysIdRoutineLog("arm")
    theta, omega = 0.0, 0.0
    count = lambda th: math.floor(th / (2.0 * math.pi) * counts)
    last = count(theta)
    for state, volts, n in tests:
        for k in range(n):
            # The loop: read the encoder, set and log the voltage, then the motor runs a loop.
            c = count(theta)
            v = volts(k * h)
            log.recordState(state)
            log.motor("arm").voltage(v).angularPosition(c / counts).angularVelocity((c - last) / counts / h)
            last = c
            theta, omega = advance(theta, omega, v, h)
            sim.stepTiming(h)
        log.recordState(State.kNone)
        # A second between tests, nothing logged: the motor coasts to rest at 0 V.
        for _ in range(steps(1.0)):
            last = count(theta)
            theta, omega = advance(theta, omega, 0.0, h)
            sim.stepTiming(h)
    # The log is written by a thread of its own: flushed, then waited for until it holds
    # every record (its size stops changing).
    wpilib.DataLogManager.getLog().flush()
    out = os.path.join(out_dir, "routine.wpilog")
    # (The thread creates the file when it gets to it: under load, after the loop has run.)
    size = -1
    while not os.path.exists(out) or size != os.path.getsize(out) or size == 0:
        size = os.path.getsize(out) if os.path.exists(out) else -1
        time.sleep(0.3)
    wpilib.DataLogManager.stop()
    shutil.move(out, path)
    shutil.rmtree(out_dir, ignore_errors=True)


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--rate", type=float, default=50.0)
    p.add_argument("--counts", type=int, default=2048)
    a = p.parse_args()
    routine(a.out, a.rate, a.counts)

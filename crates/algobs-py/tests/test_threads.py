"""The streaming observers in threads: created, used and dropped in any thread, freed wherever
the last reference goes, every method the same from any thread; two threads sharing one are
serialised (every row counted once, no crash)."""

import subprocess
import sys
import textwrap
import threading
import warnings

import numpy as np
import pytest

import algobs

A, B = 61.14, 15.14


def in_thread(f, *args):
    """`f(*args)` in a new thread: its result, or its exception raised here."""
    box = {}

    def target():
        try:
            box["value"] = f(*args)
        except BaseException as e:  # noqa: BLE001 (handed to the caller)
            box["error"] = e

    t = threading.Thread(target=target)
    t.start()
    t.join()
    if "error" in box:
        raise box["error"]
    return box["value"]


# A child interpreter: observers with a 1 s window at 1e-5 s (a ring of 2e5 samples, several MB
# each), created in one thread and dropped in another, 40 times each way. It prints the
# memory held by ten live ones and the growth over the 80 cycles, from the resident set size.
CHILD = textwrap.dedent(
    """
    import gc, os, threading
    import algobs

    def rss():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

    def make():
        obs = algobs.FiniteMemoryObserver(a=61.14, b=15.14, window=1.0, step=1e-5)
        for k in range(4):  # (the estimator is built at the first rows)
            obs.update(k * 1e-5, 0.0, 0.0)
        return obs

    def run(f, *args):
        box = []
        t = threading.Thread(target=lambda: box.append(f(*args)))
        t.start()
        t.join()
        return box[0] if box else None

    def drop(box):
        box.pop()
        gc.collect()

    gc.collect()
    base = rss()
    live = [make() for _ in range(10)]
    each = (rss() - base) / 10
    del live
    gc.collect()
    start = rss()
    for _ in range(40):
        obs = run(make)          # made in a worker, dropped here
        del obs
        gc.collect()
        box = [make()]           # made here, dropped in a worker
        run(drop, box)
    print(each, rss() - start)
    """
)


def test_created_in_one_thread_and_dropped_in_another_is_freed_silently():
    r = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    each, growth = map(float, r.stdout.split())
    # The premise: an observer holds enough memory to see (2e5 slots of 72 bytes).
    assert each > 4e6, each
    # 80 observers leaked would be 80 * each; freed, the allocator's reuse keeps it flat.
    assert growth < 8 * each, (each, growth)


@pytest.fixture(scope="module")
def log():
    sim = algobs.simulate(duration=1.0, noise=1e-3, seed=3, sine_frequency=1.0, amplitude=3.0)
    return sim.t, sim.measured, sim.input


def feed(obs, t, x, u):
    out = []
    for k in range(len(t)):
        e = obs.update(t[k], x[k], u[k])
        out.append((np.nan, np.nan) if e is None else (e.velocity, e.acceleration))
    return np.array(out)


@pytest.mark.parametrize("cls", [algobs.FiniteMemoryObserver, algobs.AlgebraicObserver])
def test_every_method_is_the_same_from_another_thread(log, cls):
    t, x, u = log
    here = cls(a=A, b=B)
    want = feed(here, t, x, u)
    there = cls(a=A, b=B)
    got = in_thread(feed, there, t, x, u)
    np.testing.assert_array_equal(got, want)
    assert in_thread(lambda: there.rows) == len(t)
    in_thread(there.reset)
    assert there.rows == 0
    # After a reset in another thread, the next rows start afresh, here.
    np.testing.assert_array_equal(feed(there, t, x, u), want)
    with pytest.raises(ValueError, match="index 1001.*does not increase"):
        in_thread(there.update, t[0], x[0], u[0])


def test_warnings_come_from_the_thread_that_fed_the_row(log):
    t, x, u = log
    obs = algobs.FiniteMemoryObserver(a=A, b=B, window=100.0)

    def fed_in_ms():
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            feed(obs, t * 1e3, x, u)
        return [str(m.message) for m in w if issubclass(m.category, algobs.AlgobsWarning)]

    got = in_thread(fed_in_ms)
    assert any("time_scale" in m for m in got), got


def test_two_threads_feeding_one_observer_are_serialised(log):
    t, x, u = log
    # (A row a thread refuses leaves a gap of a step or two: max_gap takes it as uneven.)
    obs = algobs.FiniteMemoryObserver(a=A, b=B, step=1e-3, max_gap=1.0)
    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    stamps = iter(range(10**9))
    lock = threading.Lock()
    taken, refused, errors = [0, 0], [0, 0], []

    def worker(j):
        try:
            rows(j)
        except BaseException as e:  # noqa: BLE001 (the test fails on it below)
            errors.append(e)

    def rows(j):
        for _ in range(3000):
            with lock:
                k = next(stamps)
            try:
                obs.update(k * 1e-3, np.sin(k * 1e-3), 0.0)
            except ValueError as e:
                # Stamps taken in one order may reach the observer in the other.
                assert "does not increase" in str(e) or "not after" in str(e), e
                refused[j] += 1
            else:
                taken[j] += 1
            if k % 500 == 0:
                assert obs.rows >= 0

    try:
        threads = [threading.Thread(target=worker, args=(j,)) for j in range(2)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    finally:
        sys.setswitchinterval(old)
    assert not errors, errors
    assert sum(taken) + sum(refused) == 6000
    # Each row the observer took is counted once: no update was lost or torn.
    assert obs.rows == sum(taken)
    assert min(taken) > 0

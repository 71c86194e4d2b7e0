"""Long calls release the GIL: while one runs, another Python thread keeps running. With the GIL
held, the other thread would stand still for the whole call."""

import threading
import time

import numpy as np

import sordalen as so
from conftest import ROOT


def longest_stall(call):
    """The longest pause of a busy Python thread during `call()`, and the call's duration [s]."""
    stamps = []
    stop = threading.Event()

    def busy():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=busy)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    call()
    end = time.perf_counter()
    stop.set()
    t.join()
    inside = [s for s in stamps if start <= s <= end]
    points = [start] + inside + [end]
    return max(b - a for a, b in zip(points, points[1:])), end - start


# The longest pause of the other thread during a call, as a share of the call: with the GIL held
# the pause is the whole call (proofs/python.md §3).
MAX_STALL_SHARE = 0.5
# The shortest call that tells a released GIL from a held one [s].
MIN_CALL_SECONDS = 0.05


def check(call):
    stall, duration = longest_stall(call)
    # The other thread ran during the call: no pause of more than MAX_STALL_SHARE of it.
    assert duration > MIN_CALL_SECONDS, f"call too short to tell: {duration:.3f} s"
    assert stall < MAX_STALL_SHARE * duration, (stall, duration)


def test_batch_commands_release_the_gil():
    """Checks proofs/python.md §3: `PointLaw.commands` over 2e6 poses lets another thread run (no
    pause over MAX_STALL_SHARE of the call).
    """
    law = so.PointLaw(so.Gains(1.35, 4.60))
    poses = np.random.default_rng(0).uniform(-2, 2, (2_000_000, 3))
    check(lambda: law.commands(poses))


def test_simulate_releases_the_gil():
    """Checks proofs/python.md §3: `simulate` of a 1000 s sampled corridor lets another thread run."""
    text = (ROOT / "scenarios" / "corridor.toml").read_text()
    assert "duration = 40.0" in text
    assert 'mode = "continuous"' in text
    long = text.replace("duration = 40.0", "duration = 1000.0")
    check(lambda: so.simulate(long.replace('mode = "continuous"', 'mode = "sampled"')))


def test_robustness_releases_the_gil():
    """Checks proofs/python.md §3: `robustness` of 2000 runs a cell lets another thread run."""
    check(lambda: so.robustness(ROOT / "scenarios" / "robustness_point.toml", runs=2000))

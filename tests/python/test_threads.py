"""Runs release the GIL: two runs in two Python threads overlap in time, and Python code runs while
a run is under way. (What two threads gain in wall time is a speed figure, measured by
app/python/bench/threads_speedup.py, not asserted here.)"""

from __future__ import annotations

import threading
import time

import forcelab
from conftest import SCENARIOS

def scenario():
    sc = forcelab.load_scenario(SCENARIOS / "default.yaml", set={"duration": 6.0})
    forcelab.run(sc)  # warm: the URDF cache, the allocator
    return sc


def in_threads(sc, n=2) -> list[tuple[float, float]]:
    spans: list[tuple[float, float]] = []

    def one():
        t0 = time.perf_counter()
        forcelab.run(sc)
        spans.append((t0, time.perf_counter()))

    ts = [threading.Thread(target=one) for _ in range(n)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return spans


def test_two_runs_in_two_threads_overlap():
    sc = scenario()
    (a0, a1), (b0, b1) = sorted(in_threads(sc))
    overlap = min(a1, b1) - b0
    # Holding the GIL through a run, the second thread could not even call forcelab.run until
    # the first run ended: no overlap at all.
    assert overlap > 0.5 * min(a1 - a0, b1 - b0)


def test_python_runs_while_a_run_is_under_way():
    sc = scenario()
    done = threading.Event()
    ticks = 0

    def work():
        forcelab.run(sc)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():  # this loop needs the GIL: it counts only while the run lets go
        ticks += 1
        time.sleep(0.001)
    t.join()
    # A 6 s run lasts far over 50 ms; holding the GIL it would let this loop tick about once.
    assert ticks > 50

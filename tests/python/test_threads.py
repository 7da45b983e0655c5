"""Runs release the GIL: two runs in two Python threads take less wall time than the same two in
a row, they overlap in time, and Python code runs while a run is under way."""

from __future__ import annotations

import os
import threading
import time

import pytest

import forcelab
from conftest import SANITIZED, SCENARIOS

cores = len(os.sched_getaffinity(0))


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


@pytest.mark.skipif(cores < 2, reason="needs two cores")
@pytest.mark.skipif(SANITIZED, reason="wall times under the sanitizers measure the sanitizers")
def test_two_threads_beat_two_runs_in_a_row():
    sc = scenario()

    def row() -> tuple[float, float]:
        w0, c0 = time.perf_counter(), time.process_time()
        forcelab.run(sc)
        forcelab.run(sc)
        return time.perf_counter() - w0, time.process_time() - c0

    def par() -> float:
        spans = in_threads(sc)
        return max(e for _, e in spans) - min(s for s, _ in spans)

    # Best of three of each, interleaved, so a burst of other load hits both alike. With the GIL
    # held through a run, the threads would take as long as the row (or longer); released, two
    # cores run both at once, about half the row's time.
    rows, pars = [], []
    for _ in range(3):
        rows.append(row())
        pars.append(par())
    row_wall, row_cpu = min(rows)
    par_wall = min(pars)
    print(f"two runs in a row {row_wall:.3f} s ({row_cpu:.3f} s CPU), in two threads "
          f"{par_wall:.3f} s")
    # A machine that gives this process less than 0.8 of a core while one run goes (other work
    # on a shared machine: its scheduler shares the cores between sessions, not threads) cannot
    # show two cores' worth; the overlap test below still shows the GIL is released.
    if row_cpu / row_wall < 0.8:
        pytest.skip(f"the machine gave one run {row_cpu / row_wall:.2f} of a core: oversubscribed")
    assert par_wall < row_wall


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

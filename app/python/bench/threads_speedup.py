#!/usr/bin/env python3
"""Two runs in two Python threads against the same two runs in a row: what releasing the GIL gains
in wall time (best of N of each, interleaved, so a burst of other load hits both alike). A figure,
not a test: tests/python/test_threads.py shows the GIL is released without timing anything.

    PYTHONPATH=build/python /usr/bin/python3 app/python/bench/threads_speedup.py [N]
"""

from __future__ import annotations

import os
import pathlib
import sys
import threading
import time

import forcelab

SCENARIO = pathlib.Path(__file__).resolve().parents[3] / "assets" / "scenarios" / "default.yaml"


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    sc = forcelab.load_scenario(SCENARIO, set={"duration": 6.0, "expect": ""})
    forcelab.run(sc)  # warm: the URDF cache, the allocator

    def row() -> float:
        t0 = time.perf_counter()
        forcelab.run(sc)
        forcelab.run(sc)
        return time.perf_counter() - t0

    def par() -> float:
        ts = [threading.Thread(target=forcelab.run, args=(sc,)) for _ in range(2)]
        t0 = time.perf_counter()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        return time.perf_counter() - t0

    rows, pars = [], []
    for _ in range(n):
        rows.append(row())
        pars.append(par())
    r, p = min(rows), min(pars)
    print(f"cores {len(os.sched_getaffinity(0))}, load {os.getloadavg()[0]:.2f}: two runs in a row "
          f"{r:.3f} s, in two threads {p:.3f} s ({r / p:.2f}x)")


if __name__ == "__main__":
    main()

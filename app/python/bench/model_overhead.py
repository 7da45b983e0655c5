#!/usr/bin/env python3
"""The binding's overhead on forcelab.Model's calls: each call timed from Python, minus the same
C++ call timed by forcelab_bench (BM_py_*, tests/bench/bench_python.cpp, which runs exactly
app/python/model_calls.hpp). README "From Python" quotes its table.

    PYTHONPATH=build/python /usr/bin/python3 app/python/bench/model_overhead.py [BUILD_DIR]

Both sides are CPU time (time.process_time here, Google Benchmark's cpu_time there), the minimum
over repetitions: on a shared machine, wall time counts the other processes' turns. The one-joint
pendulum (tests/bench/one_joint.urdf), whose calls cost least, gives the overhead with the least
noise from the model's own time.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
import timeit
from pathlib import Path

import numpy as np

import forcelab

BUILD = Path(sys.argv[1] if len(sys.argv) > 1 else "build")
SOURCE = Path(__file__).resolve().parents[3]
ARMS = {1: SOURCE / "tests/bench/one_joint.urdf", 6: SOURCE / "assets/arms/ddarm2.urdf",
        7: SOURCE / "assets/arms/panda.urdf"}
CALLS = ["fk", "jacobian", "rnea", "gravity", "mass_matrix", "task_inverse"]
REPEATS = 7


def cpp_times() -> dict[tuple[str, int], float]:
    """ns per call of each BM_py_<call>/<joints>, the minimum over the repetitions."""
    out = subprocess.run(
        [str(BUILD / "bin" / "forcelab_bench"), "--benchmark_filter=BM_py_",
         "--benchmark_format=json", f"--benchmark_repetitions={REPEATS}"],
        check=True, capture_output=True, text=True).stdout
    best: dict[tuple[str, int], float] = {}
    for b in json.loads(out[out.index("{"):])["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        name, joints = b["run_name"][len("BM_py_"):].split("/")
        scale = {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
        key = (name, int(joints))
        best[key] = min(best.get(key, float("inf")), b["cpu_time"] * scale)
    return best


def per_call(f) -> float:
    """CPU ns per call of f, the minimum over REPEATS runs of about a second each."""
    t = timeit.Timer(f, timer=time.process_time)
    number, _ = t.autorange()
    number *= 5
    return min(t.repeat(REPEATS, number)) / number * 1e9


def python_times() -> dict[tuple[str, int], float]:
    best = {}
    rng = np.random.default_rng(42)
    for n, urdf in ARMS.items():
        m = forcelab.Model(str(urdf))
        q, qd, qdd = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-3, 3, n)
        v = np.array([0.05, -0.02, 0.1, 0.1, 0.0, -0.2])
        calls = {
            "fk": lambda: m.fk(q),
            "jacobian": lambda: m.jacobian(q),
            "rnea": lambda: m.rnea(q, qd, qdd),
            "gravity": lambda: m.gravity(q),
            "mass_matrix": lambda: m.mass_matrix(q),
            "task_inverse": lambda: m.task_inverse(q, v),
        }
        for name, f in calls.items():
            best[(name, n)] = per_call(f)
    best[("loop", 0)] = per_call(lambda: None)  # the timing loop's own cost: not the binding's
    return best


def main() -> None:
    cpp, py = cpp_times(), python_times()
    loop = py[("loop", 0)]
    print("| call | C++, 1 / 6 / 7 joints (ns) | from Python (ns) | binding overhead (ns) |")
    print("|---|---|---|---|")
    worst = {n: 0.0 for n in ARMS}
    for c in CALLS:
        cells = []
        for n in ARMS:
            over = py[(c, n)] - loop - cpp[(c, n)]
            worst[n] = max(worst[n], over)
            cells.append((cpp[(c, n)], py[(c, n)] - loop, over))
        print(f"| `{c}` | " + " / ".join(f"{a:.0f}" for a, _, _ in cells) + " | " +
              " / ".join(f"{b:.0f}" for _, b, _ in cells) + " | " +
              " / ".join(f"{o:.0f}" for _, _, o in cells) + " |")
    print(f"\nthe timing loop's own {loop:.0f} ns a call subtracted; largest overhead "
          + ", ".join(f"{worst[n]:.0f} ns ({n} joints)" for n in ARMS))


if __name__ == "__main__":
    main()

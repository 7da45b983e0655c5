#!/usr/bin/env python3
"""How soon Ctrl-C stops a long forcelab.run, forcelab.sweep and forcelab.test: SIGINT raised from a timer
thread (signal.raise_signal, as tests/python/test_interrupt.py does) at a random moment of a 60 s
run, and the time until KeyboardInterrupt reaches the caller. README "From Python" quotes it.

    PYTHONPATH=build/python /usr/bin/python3 app/python/bench/interrupt_latency.py [TRIALS]
"""

from __future__ import annotations

import random
import signal
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

import forcelab


def latency(call) -> float:
    when: list[float] = []

    def fire():
        when.append(time.perf_counter())
        signal.raise_signal(signal.SIGINT)

    threading.Timer(random.uniform(0.2, 0.8), fire).start()
    try:
        call()
    except KeyboardInterrupt:
        return time.perf_counter() - when[0]
    raise RuntimeError("the call ended before the signal")


def report(name: str, ms: list[float]) -> None:
    ms = sorted(ms)
    print(f"{name}: {len(ms)} trials, median {statistics.median(ms):.1f} ms, "
          f"90th percentile {ms[int(0.9 * (len(ms) - 1))]:.1f} ms, max {ms[-1]:.1f} ms")


def main() -> None:
    trials = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    random.seed(1)
    sc = forcelab.load_scenario("default.yaml", set={"duration": 60.0})
    report("run", [1e3 * latency(lambda: forcelab.run(sc)) for _ in range(trials)])
    with tempfile.TemporaryDirectory() as d:
        spec = Path(d) / "sweep.yaml"
        spec.write_text("scenario: default.yaml\nseeds: 4\naxes:\n  duration: [60]\n"
                        "  controller.gains.Kfi: [6, 20]\nmap: {x: controller.gains.Kfi, y: duration}\n")
        report("sweep, 2 jobs",
               [1e3 * latency(lambda: forcelab.sweep(spec, jobs=2)) for _ in range(trials)])
        suite = Path(d) / "suite"
        suite.mkdir()
        press = (Path(forcelab.asset_dir()) / "scenarios" / "default.yaml").read_text()
        for k in range(4):
            (suite / f"s{k}.yaml").write_text(press.replace("duration: 4.0", "duration: 60"))
        report("test, 2 jobs",
               [1e3 * latency(lambda: forcelab.test(suite, jobs=2)) for _ in range(trials)])


if __name__ == "__main__":
    main()

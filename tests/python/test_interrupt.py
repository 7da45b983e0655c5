"""Ctrl-C in Python (SIGINT, as signal.raise_signal sends it from a timer thread) stops a long
run or sweep with KeyboardInterrupt at once, and leaves nothing behind."""

from __future__ import annotations

import signal
import threading
import time

import pytest

import forcelab
from conftest import SANITIZED, SCENARIOS


def interrupt_after(seconds: float) -> list[float]:
    """Raises SIGINT in this process after `seconds`; returns a list that gets the time it did."""
    when: list[float] = []

    def fire():
        when.append(time.perf_counter())
        signal.raise_signal(signal.SIGINT)

    threading.Timer(seconds, fire).start()
    return when


# The bound the brief sets for any run: a second. The module's own latency is its poll period
# (10 ms) plus one control cycle; the README gives the measured figures (scripts in
# app/python/bench/).
BOUND_S = 1.0


def test_ctrl_c_stops_a_60_s_run():
    sc = forcelab.load_scenario(SCENARIOS / "default.yaml", set={"duration": 60.0})
    when = interrupt_after(0.5)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        forcelab.run(sc)
    t1 = time.perf_counter()
    assert when, "the timer did not fire"
    latency = t1 - when[0]
    print(f"KeyboardInterrupt {latency * 1000:.1f} ms after SIGINT, {t1 - t0:.2f} s into the run")
    assert t1 - t0 < 10.0  # far from the 60 s run's end (several seconds of wall time even here)
    assert latency < BOUND_S
    # The module is usable again at once, and Ctrl-C did not become the program's stop flag.
    # (default.yaml's expectations dropped, as --no-expect: their 0.5 s window is past 0.2 s.)
    assert forcelab.run(sc.with_(duration=0.2, expect="")).rows == 61


@pytest.mark.skipif(SANITIZED, reason="the sweep under ASan takes minutes")
def test_ctrl_c_stops_a_sweep(tmp_path):
    spec = tmp_path / "sweep.yaml"
    spec.write_text(
        f"scenario: {SCENARIOS / 'default.yaml'}\nseeds: 4\n"
        "axes:\n  duration: [30]\n  controller.gains.Kfi: [6, 20]\n  surface.stiffness: [1e4, 2e4]\n"
        "map: {x: controller.gains.Kfi, y: surface.stiffness}\n"
    )
    seen = []
    when = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        forcelab.sweep(spec, jobs=2, progress=seen.append, progress_period=0.1)
    latency = time.perf_counter() - when[0]
    print(f"sweep: KeyboardInterrupt {latency * 1000:.1f} ms after SIGINT")
    assert latency < BOUND_S
    assert list(tmp_path.iterdir()) == [spec]  # nothing written


def test_a_progress_callback_that_raises_stops_the_sweep(tmp_path):
    spec = tmp_path / "sweep.yaml"
    spec.write_text(
        f"scenario: {SCENARIOS / 'default.yaml'}\nseeds: 2\n"
        "axes:\n  duration: [30]\n  controller.gains.Kfi: [6, 20]\n"
        "map: {x: controller.gains.Kfi, y: duration}\n"
    )

    class Stop(Exception):
        pass

    def progress(p):
        raise Stop(p["done"])

    t0 = time.perf_counter()
    with pytest.raises(Stop):
        forcelab.sweep(spec, jobs=2, progress=progress, progress_period=0.1)
    assert time.perf_counter() - t0 < 10.0  # four 30 s runs did not run to their ends

"""A run's memory is returned when its Run is dropped: the process's RSS stays flat over 200
runs."""

from __future__ import annotations

import gc
import os

import pytest

import forcelab
from conftest import SANITIZED, SCENARIOS


def rss_mib() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


@pytest.mark.skipif(SANITIZED, reason="ASan's quarantine keeps freed memory on purpose")
def test_rss_flat_after_200_runs():
    sc = forcelab.load_scenario(SCENARIOS / "default.yaml", set={"duration": 1.0})

    def one():
        r = forcelab.run(sc)
        r.log, r.summary, r.metrics  # every part a user reads, made and dropped
        return r.rows

    # Warm up: each run's simulation is built on a thread of its own, and glibc gives threads
    # their own malloc arenas (up to 8 per core); once each arena has held a run, memory is
    # reused rather than taken from the system.
    for _ in range(60):
        one()
    gc.collect()
    before = rss_mib()
    rows = [one() for _ in range(200)]
    gc.collect()
    growth = rss_mib() - before
    # What a leak would cost: a run kept whole is its simulation (about 7 MiB, Bullet's pools)
    # and its log; even a leaked log ring alone is rows x 240 B, 72 KiB here, 14 MiB over 200
    # runs. 4 MiB is well under that and well over the allocator's jitter (0 measured here).
    leaked_logs = 200 * rows[0] * 240 / 2**20
    assert leaked_logs > 3 * 4
    print(f"RSS {before:.1f} MiB before, growth {growth:.2f} MiB after 200 runs")
    assert growth < 4.0

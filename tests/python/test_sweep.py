"""forcelab.sweep against forcelab sweep: the same rows as results.csv, whatever the jobs, with
progress reported on the caller's thread."""

from __future__ import annotations

import threading

import pytest

import forcelab
from conftest import SANITIZED, SCENARIOS, cli, read_csv

SPEC = f"""scenario: {SCENARIOS / 'default.yaml'}
seeds: 2
axes:
  duration: [1.5]
  controller.gains.Kfi: [6, 40]
  surface.stiffness: [1.0e4, 1.0e7]
map: {{x: controller.gains.Kfi, y: surface.stiffness}}
"""


@pytest.fixture
def spec(tmp_path):
    p = tmp_path / "spec.yaml"
    p.write_text(SPEC)
    return p


def test_rows_equal_results_csv(tmp_path, spec):
    cli("sweep", str(spec), "--out", str(tmp_path / "cli"), "--jobs", "2", "--set", "sensor.noise=0.2")
    header, cells = read_csv(tmp_path / "cli" / "results.csv")
    seen = []
    main = threading.get_ident()

    def progress(p):
        assert threading.get_ident() == main  # called on the caller's thread
        seen.append(p)

    rows = forcelab.sweep(spec, jobs=2, progress=progress, set={"sensor.noise": 0.2},
                          progress_period=0.05)
    assert len(rows) == len(cells) == 8
    for row, line in zip(rows, cells):
        assert list(row) == header
        for key, cell in zip(header, line):
            v = row[key]
            if cell == "":
                assert v is None, key
            elif isinstance(v, str):
                assert v == cell, key
            else:
                assert v == float(cell), key  # results.csv's 6 digits, read back
    assert {r["class"] for r in rows} <= {"settled", "oscillating", "contact_lost", "safety_stop"}
    assert seen and seen[-1]["done"] == seen[-1]["total"] == 8
    assert sum(seen[-1]["classes"].values()) == 8


@pytest.mark.skipif(SANITIZED, reason="runs the sweep three times")
def test_jobs_do_not_change_the_rows(spec):
    one = forcelab.sweep(spec, jobs=1)
    assert forcelab.sweep(spec, jobs=2) == one
    assert forcelab.sweep(spec, jobs=3) == one


def test_invalid_points_are_rows_with_their_reason(tmp_path):
    p = tmp_path / "spec.yaml"
    p.write_text(SPEC.replace("[1.0e4, 1.0e7]", "[1.0e4, 1.0e9]"))  # 1e9 N/m: over the range
    rows = forcelab.sweep(p, jobs=2)
    bad = [r for r in rows if r["surface.stiffness"] == 1e9]
    assert bad and all(r["class"] == "invalid" for r in bad)
    assert all("surface.stiffness" in r["reason"] for r in bad)
    assert all(r["z.peak_force"] is None for r in bad)
    pandas = pytest.importorskip("pandas")
    df = pandas.DataFrame(rows)
    assert list(df.columns) == list(rows[0]) and len(df) == 8

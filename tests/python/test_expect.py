"""Expectations from Python (issue 16's expect:): Run.expectations is the headless run's judgement
(summary.json's list) and forcelab.test is `forcelab test`: the same files, the same verdicts, the
same failure lines, on the sweep runner's workers; Ctrl-C stops it."""

from __future__ import annotations

import json
import re
import signal
import threading
import time
from pathlib import Path

import pytest

import forcelab
from conftest import SANITIZED, SCENARIOS, cli

# default.yaml's press for 1.5 s with two expectations: one that holds (its own first contact)
# and one that cannot (the reference is 10 N: the mean force of the last 0.3 s is far from 50 N).
_DEFAULT = (SCENARIOS / "default.yaml").read_text()
PRESS = (_DEFAULT[:_DEFAULT.index("\nexpect:")].replace("duration: 4.0", "duration: 1.5")
         + "\nexpect:\n  - {metric: first_contact, near: 0.5, tol: 0.03}\n"
         "  - {signal: TrueForc, axis: z, stat: mean, last: 0.3, near: 50, tol: 1}\n")
FAIL_LINE = PRESS.splitlines().index(
    "  - {signal: TrueForc, axis: z, stat: mean, last: 0.3, near: 50, tol: 1}") + 1


def test_run_expectations_are_the_cli_summary_s(tmp_path):
    out = tmp_path / "cli"
    p = cli("--headless", "--quiet", "--scenario", str(SCENARIOS / "default.yaml"), "--out",
            str(out))
    assert p.returncode == 0
    cli_summary = json.loads((out / "summary.json").read_text())
    run = forcelab.run(SCENARIOS / "default.yaml")
    assert run.expectations == cli_summary["expectations"]
    assert len(run.expectations) == 6  # default.yaml's expect: block
    assert all(e["state"] == "pass" and e["pass"] is True for e in run.expectations)
    assert run.summary["expectations_met"] == 6 and run.summary["expectations_failed"] == 0
    assert run.passed
    first = run.expectations[0]
    assert set(first) >= {"line", "text", "state", "pass", "measured", "measured_text"}
    # The entry's line in default.yaml, and its text as the CLI words it.
    lines = (SCENARIOS / "default.yaml").read_text().splitlines()
    assert lines[first["line"] - 1].strip().startswith("- {signal: TrueForc, axis: z")
    assert first["text"].startswith("mean TrueForc z over the last 0.5 s")
    # The mean force of the last 0.5 s, measured within the 0.2 N the file allows around 10 N.
    assert abs(first["measured"] - 10.0) <= 0.2


def test_a_failed_expectation(tmp_path, scenario_file):
    path = scenario_file(PRESS)
    run = forcelab.run(path)
    states = [e["state"] for e in run.expectations]
    assert states == ["pass", "fail"]
    failed = run.expectations[1]
    assert failed["pass"] is False and failed["line"] == FAIL_LINE
    assert failed["measured"] is not None and abs(failed["measured"] - 50) > 1
    assert not run.passed
    p = cli("--headless", "--quiet", "--scenario", str(path), "--out", str(tmp_path / "o"),
            check=False)
    assert p.returncode == 4  # the CLI's exit status for a failed expectation
    cli_summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert run.expectations == cli_summary["expectations"]


def test_a_scenario_without_expectations():
    run = forcelab.run(SCENARIOS / "default.yaml", set={"expect": "", "duration": 0.5})
    assert run.expectations == []
    assert "expectations" not in run.summary
    assert run.passed


LINE = re.compile(r"^(PASS|FAIL)\s+[0-9.]+ s  (\S+?)(?:: (.*?))?(?: \(and (\d+) more\))?$")


@pytest.fixture
def suite(tmp_path):
    """A folder as a user keeps one: a passing and a failing scenario, a broken one, one without
    expectations (skipped) and a file that is not a scenario (skipped)."""
    d = tmp_path / "suite"
    (d / "sub").mkdir(parents=True)
    passing = PRESS.replace("  - {signal: TrueForc, axis: z, stat: mean, last: 0.3, near: 50, "
                            "tol: 1}\n", "")
    (d / "a_pass.yaml").write_text(passing)
    (d / "sub" / "b_fail.yaml").write_text(PRESS)
    (d / "c_broken.yaml").write_text(PRESS.replace("duration: 1.5", "duration: -1"))
    (d / "d_plain.yaml").write_text("duration: 1.0\n")
    (d / "e_other.yaml").write_text("name: not a scenario\n")
    return d


def test_forcelab_test_on_a_folder_is_the_cli_s(suite):
    p = cli("test", str(suite), "--jobs", "2", check=False)
    assert p.returncode == 4
    cli_results = {}
    for line in p.stdout.splitlines():
        m = LINE.match(line)
        if m:
            cli_results[m.group(2)] = (m.group(1) == "PASS", m.group(3))
    assert p.stdout.splitlines()[-1] == "1 passed, 2 failed"

    results = forcelab.test(suite, jobs=2)
    assert [Path(r["path"]).name for r in results] == ["a_pass.yaml", "c_broken.yaml",
                                                       "b_fail.yaml"]  # the walk's sorted order
    assert {r["path"]: (r["passed"], r["message"]) for r in results} == cli_results
    by = {Path(r["path"]).name: r for r in results}
    assert by["a_pass.yaml"]["passed"] and by["a_pass.yaml"]["failures"] == []
    assert [e["state"] for e in by["a_pass.yaml"]["expectations"]] == ["pass"]
    fail = by["b_fail.yaml"]
    assert not fail["passed"] and fail["message"].startswith(f"line {FAIL_LINE}: ")
    assert [e["state"] for e in fail["expectations"]] == ["pass", "fail"]
    broken = by["c_broken.yaml"]
    assert not broken["passed"] and "duration" in broken["message"]
    assert broken["expectations"] == []
    assert all(r["wall_s"] > 0 and r["kept"] is None for r in results)


def test_forcelab_test_keeps_outputs(tmp_path, suite):
    out = tmp_path / "kept"
    results = forcelab.test([suite / "sub" / "b_fail.yaml", suite / "a_pass.yaml"], jobs=1,
                            out=out)
    kept = {Path(r["path"]).name: r["kept"] for r in results}
    assert kept["a_pass.yaml"] is None  # only failed ones without keep_logs
    assert (Path(kept["b_fail.yaml"]) / "log.csv").is_file()
    summary = json.loads((Path(kept["b_fail.yaml"]) / "summary.json").read_text())
    assert summary["expectations"] == results[0]["expectations"]


def test_forcelab_test_filter_and_set(suite):
    results = forcelab.test(suite, filter="a_*", set={"duration": 1.0})
    assert [Path(r["path"]).name for r in results] == ["a_pass.yaml"]
    assert results[0]["passed"]


def test_forcelab_test_errors(tmp_path, suite):
    with pytest.raises(FileNotFoundError, match="found no such file or folder"):
        forcelab.test(tmp_path / "missing")
    with pytest.raises(ValueError, match="found no scenario with expectations"):
        forcelab.test(suite / "d_plain.yaml")
    with pytest.raises(ValueError, match="jobs"):
        forcelab.test(suite, jobs=-1)
    with pytest.raises(ValueError, match="keep_logs: needs out"):
        forcelab.test(suite, keep_logs=True)
    with pytest.raises(forcelab.ScenarioError, match=r"--set a\[x=1: key 'a\[x': found a malformed"):
        forcelab.test(suite, set={"a[x": 1})
    # A well-formed override the scenarios reject fails each of them, as in `forcelab test --set`.
    results = forcelab.test(suite / "a_pass.yaml", set={"no.such.key": 1})
    assert not results[0]["passed"]
    p = cli("test", str(suite / "a_pass.yaml"), "--set", "no.such.key=1", check=False)
    m = LINE.match(p.stdout.splitlines()[0])
    assert m and m.group(1) == "FAIL" and results[0]["message"] == m.group(3)
    assert results[0]["message"].startswith("--set no.such.key=1: key 'no': found an unknown key")


def test_forcelab_test_is_not_collected_by_pytest():
    assert forcelab.test.__test__ is False  # `from forcelab import test` in a user's test file


@pytest.mark.skipif(SANITIZED, reason="the Release run measures the latency; here it is minutes")
def test_ctrl_c_stops_forcelab_test(tmp_path):
    d = tmp_path / "long"
    d.mkdir()
    for k in range(4):
        (d / f"s{k}.yaml").write_text(PRESS.replace("duration: 1.5", "duration: 60"))
    when: list[float] = []

    def fire():
        when.append(time.perf_counter())
        signal.raise_signal(signal.SIGINT)

    threading.Timer(0.5, fire).start()
    with pytest.raises(KeyboardInterrupt):
        forcelab.test(d, jobs=2, out=tmp_path / "out", keep_logs=True)
    latency = time.perf_counter() - when[0]
    print(f"forcelab.test: KeyboardInterrupt {latency * 1000:.1f} ms after SIGINT")
    # As test_interrupt.py: the brief's bound for any run (a second) is asserted, not the 0.1 s
    # the module is built for (its 10 ms poll, a 3 ms cycle, the workers' join): on CI's shared
    # 2 cores a scheduler's delay is not the module's. The README gives the measured latency.
    assert latency < 1.0
    assert not (tmp_path / "out").exists()  # nothing kept of an interrupted suite

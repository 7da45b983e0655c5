"""Shared fixtures of the Python module's tests (tests/python, run by ctest through pytest).

The build sets FORCELAB_BIN (the program, for the CLI side of each comparison), FORCELAB_SOURCE
(the source tree) and FORCELAB_BUILD (the build folder); PYTHONPATH points at <build>/python.
FORCELAB_SANITIZED is set when the module was built with the sanitizers (CI's ASan stage).
"""

from __future__ import annotations

import csv
import os
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("FORCELAB_SOURCE", Path(__file__).resolve().parents[2]))
BUILD = Path(os.environ.get("FORCELAB_BUILD", SOURCE / "build"))
BIN = Path(os.environ.get("FORCELAB_BIN", BUILD / "bin" / "forcelab"))
SANITIZED = os.environ.get("FORCELAB_SANITIZED", "") not in ("", "0")
SCENARIOS = SOURCE / "assets" / "scenarios"


def program_env() -> dict[str, str]:
    """The environment for this build's programs: without the ASan runtime preloaded for the
    interpreter under the sanitizers (an instrumented program carries its own)."""
    return {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


def cli(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    """Runs the real program (the CLI side of a comparison). Exit 3 (a safety stop) and 4 (an
    expectation failed: a scenario's expect: block under other overrides) are finished runs with
    their outputs written."""
    p = subprocess.run([str(BIN), *args], capture_output=True, text=True, timeout=600,
                       env=program_env())
    if check and p.returncode not in (0, 3, 4):
        raise AssertionError(f"forcelab {' '.join(args)}: exit {p.returncode}: {p.stderr}")
    return p


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture
def scenario_file(tmp_path: Path):
    """Writes a scenario file into the test's folder: scenario_file(text, name="s.yaml")."""

    def write(text: str, name: str = "s.yaml") -> Path:
        p = tmp_path / name
        p.write_text(text)
        return p

    return write

"""README "From Python" stays true: its example is app/python/examples/press.py, and what it
prints is what the example prints."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from conftest import SOURCE


def section() -> str:
    text = (SOURCE / "README.md").read_text()
    start = text.index("## From Python\n")
    end = text.index("\n## ", start + 1)
    return text[start:end]


def test_the_example_is_the_file():
    blocks = re.findall(r"```python\n(.*?)```", section(), re.S)
    assert blocks, "no python block in README 'From Python'"
    assert blocks[0] == (SOURCE / "app/python/examples/press.py").read_text()


def test_the_example_prints_what_the_readme_shows(tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    figure = tmp_path / "press.png"
    out = subprocess.run([sys.executable, str(SOURCE / "app/python/examples/press.py"),
                          str(figure)], capture_output=True, text=True, check=True,
                         env=dict(os.environ), cwd=tmp_path).stdout
    shown = re.findall(r"!\[.*?\]\(docs/python_press.png\)\n\n```\n(.*?)```", section(), re.S)
    assert shown and out == shown[0]
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

"""cmake --install puts the package where Debian's python3 finds it, with its own assets."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import BUILD


@pytest.mark.parametrize("prefix", ["/usr/local", "/usr"])
def test_install_into_a_destdir(tmp_path, prefix):
    env = dict(os.environ, DESTDIR=str(tmp_path))
    subprocess.run(["cmake", "--install", str(BUILD), "--component", "python", "--prefix", prefix],
                   check=True, env=env, capture_output=True)
    site = f"lib/python{sys.version_info.major}.{sys.version_info.minor}/dist-packages"
    pkg = tmp_path / prefix.lstrip("/") / site / "forcelab"
    names = {p.name for p in pkg.iterdir()}
    assert {"__init__.py", "_forcelab.pyi", "py.typed", "assets"} <= names
    assert any(n.startswith("_forcelab.cpython-") and n.endswith(".so") for n in names)
    assert (pkg / "assets" / "scenarios" / "default.yaml").is_file()
    # Where Debian's python3 looks (without the DESTDIR): on its own sys.path.
    clean = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    path = subprocess.run(["/usr/bin/python3", "-c", "import sys; print('\\n'.join(sys.path))"],
                          check=True, capture_output=True, text=True, env=clean).stdout.split()
    assert str(Path(prefix) / site) in path
    # The installed package imports and runs from there alone: the build tree is not on the
    # path, and its asset folder is its own copy.
    code = (f"import sys; sys.path.insert(0, {str(pkg.parent)!r}); import forcelab; "
            "print(forcelab.__file__); print(forcelab.asset_dir()); "
            "print(forcelab.run('default.yaml', set={'duration': 0.2, 'expect': ''}).rows)")
    out = subprocess.run(["/usr/bin/python3", "-c", code], check=True, capture_output=True,
                         text=True, env=clean, cwd=tmp_path).stdout.split()
    assert out[0] == str(pkg / "__init__.py")
    assert out[1] == str(pkg / "assets")
    assert out[2] == "61"

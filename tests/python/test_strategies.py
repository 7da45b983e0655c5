"""forcelab.strategies() is the table --list-controllers prints: the same strategies in the same
order, with the same equations, laws, gains, defaults, ranges and units."""

from __future__ import annotations

import re

import forcelab
from conftest import cli


def default_text(g: dict) -> str:
    """A default as --list-controllers prints it (cli.cpp printDefault)."""
    v = g["default"]
    if not isinstance(v, list):
        v = [v]
    if len(set(v)) == 1 and g["shape"] != "vector":
        return f"{v[0]:g}" + (" x I_j" if g["default_per_joint_inertia"] else "")
    return "[" + ", ".join(f"{x:g}" for x in v) + "]"


def test_strategies_are_the_list_controllers_table():
    out = cli("--list-controllers").stdout
    blocks = out.split("\n\n")[1:]  # after the introduction
    listed = [b for b in blocks if b.strip()]
    mine = forcelab.strategies()
    assert len(mine) == len(listed) == 13
    for s, block in zip(mine, listed):
        lines = block.splitlines()
        assert lines[0] == f"{s['type']}  (eq. {s['equation']})  {s['title']}"
        assert lines[1].strip() == s["law"]
        gain_lines = lines[2::2]
        assert len(gain_lines) == len(s["gains"]), s["type"]
        for g, line in zip(s["gains"], gain_lines):
            m = re.match(r"^    (\S+)\s+default (.*?)(?: \(or (.*?)\))?  range \[(.*?), (.*?)\]"
                         r"(?:  unit (.*?))?(?: \(rotational: (.*?)\))?(?:  \(arms of (\d) joints\))?$",
                         line)
            assert m, line
            name, default, default_from, lo, hi, unit, rot, arms = m.groups()
            assert name == g["name"]
            assert default == default_text(g)
            assert default_from == g["default_from"]
            assert (lo, hi) == (f"{g['min']:g}", f"{g['max']:g}")
            assert (unit or "") == g["unit"]
            assert rot == g["rot_unit"]
            assert int(arms or 0) == g["min_joints"]
        docs = lines[3::2]
        assert [d.strip() for d in docs] == [g["doc"] for g in s["gains"]]
    assert [s["type"] for s in mine][:3] == ["proportional", "integral", "pi"]

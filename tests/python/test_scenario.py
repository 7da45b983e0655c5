"""forcelab.load_scenario: keys as attributes and dotted names, modified copies through the --set
machinery, and runs of either."""

from __future__ import annotations

import os

import numpy as np
import pytest

import forcelab
from conftest import SCENARIOS


def strategy(type_: str) -> dict:
    return next(s for s in forcelab.strategies() if s["type"] == type_)


def default_of(type_: str, gain: str):
    return next(g for g in strategy(type_)["gains"] if g["name"] == gain)["default"]


def test_keys_read_as_attributes_and_dotted_names():
    sc = forcelab.load_scenario(SCENARIOS / "paper_gains_integral.yaml")
    assert sc.duration == 4.0 and sc["duration"] == 4.0
    assert sc.surface.stiffness == 1.0e4 == sc["surface.stiffness"]
    assert sc.controller.type == "integral"
    # The file's gains, a single number filling every axis as the parser's scalar rule says:
    # Kfi has one unit on all axes (all six), Kv a rotational unit of its own (x, y, z only;
    # the rotational axes keep their defaults).
    assert sc["controller.gains.Kfi"] == [22.5] * 6
    assert sc.controller.gains.Kfi[2] == 22.5 == sc["controller.gains.Kfi[2]"]
    assert sc["controller.gains.Kv"] == [10, 10, 10] + default_of("integral", "Kv")[3:]
    # A gain the file leaves out has the value the run starts with: the registry's default.
    assert sc["controller.gains.Kff"] == default_of("integral", "Kff")
    assert "controller.gains.Kn" not in sc  # a seven-joint gain on a six-joint arm
    assert sc["arm.q0"] == pytest.approx([0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0])
    assert sc.arm.tool_frame == "tool_tip"
    assert sc["hybrid.force_axes"] == ["z"] and sc.hybrid.switching == "bidirectional"
    assert sc["input[0].axes"] == [0, 0, 0.5, 0, 0, 0]
    assert "controller.gains.Kfi" in sc.keys() and "surface.position" in sc.keys()
    assert sc.get("surface.restitution", "none") == "none"


def test_events_and_the_running_strategys_gains():
    sc = forcelab.load_scenario(SCENARIOS / "force_steps.yaml")
    assert sc["events[0].t"] == 3.0
    assert sc["events[0].controller.type"] == "proportional"
    assert sc["events[0].controller.gains.Kfp"] == [0.5] * 6  # a task gain: every axis
    assert sc["events[1].gains"] == {"Kfp": [2.0] * 6}
    assert "events[1].gains.Kfp" in sc.keys()


def test_with_returns_a_modified_copy():
    sc = forcelab.load_scenario(SCENARIOS / "default.yaml")
    b = sc.with_({"controller.gains.Kfi": 30, "surface.stiffness": 2e4}, seed=3)
    assert b["controller.gains.Kfi"] == [30.0] * 6 and b.surface.stiffness == 2e4 and b.seed == 3
    assert sc["controller.gains.Kfi"] == default_of("integral", "Kfi")
    assert sc.surface.stiffness == 1e4 and sc.seed == 1 and sc.overrides == []
    assert b.overrides == ["controller.gains.Kfi=30", "surface.stiffness=20000.0", "seed=3"]
    # Overrides stack: a copy of a copy keeps the first ones, in order.
    c = b.with_({"controller.type": "pi"})
    assert c.controller.type == "pi" and c.seed == 3 and c["controller.gains.Kfi"] == [30.0] * 6
    with pytest.raises(forcelab.ScenarioError, match="'impedance' does not have"):
        b.with_({"controller.type": "impedance"})  # Kfi=30 still applies, as with the CLI
    # The replay rule: another controller.type drops the file's gains of the original law.
    p = forcelab.load_scenario(SCENARIOS / "paper_gains_integral.yaml").with_(
        {"controller.type": "pi"})
    assert p["controller.gains.Kfi"] == default_of("pi", "Kfi")
    # Values handed out are copies: changing one changes nothing in the scenario.
    q0 = sc["arm.q0"]
    q0[0] = 9
    d = sc.to_dict()
    d["surface"]["stiffness"] = 1
    assert sc["arm.q0"][0] == 0.0 and sc.surface.stiffness == 1e4
    # Indexed keys and Python values of every kind go through as --set text.
    e = sc.with_({"controller.gains.Kv[2]": np.float64(150), "arm.q0": np.zeros(6),
                  "hybrid.force_axes": ["z", "x"], "input": [{"t": 0, "axes": [0, 0, 1, 0, 0, 0]}]})
    assert e["controller.gains.Kv[2]"] == 150 and e["arm.q0"] == [0.0] * 6
    assert e["hybrid.force_axes"] == ["x", "z"] and e["input[0].axes"][2] == 1


def test_a_modified_copy_runs_as_the_same_overrides_on_the_path():
    sc = forcelab.load_scenario(SCENARIOS / "default.yaml", set={"duration": 1.0})
    sets = {"controller.type": "pd", "surface.stiffness": 3e4}
    a = forcelab.run(sc.with_(sets))
    b = forcelab.run(SCENARIOS / "default.yaml", set={"duration": 1.0, **sets})
    c = forcelab.run(sc, set=sets)
    for col in ("t", "TrueForc[2]", "MezForc[2]", "Tau[1]", "controller"):
        assert np.array_equal(a.log[col], b.log[col]) and np.array_equal(a.log[col], c.log[col])
    assert a.summary["controller"] == "pd" and a.scenario.controller.type == "pd"


def test_the_same_seed_gives_the_same_log_and_another_seed_another():
    sc = forcelab.load_scenario(SCENARIOS / "default.yaml", set={"duration": 1.0})
    a, b, c = forcelab.run(sc), forcelab.run(sc), forcelab.run(sc.with_(seed=2))
    assert np.array_equal(a.log["MezForc[2]"], b.log["MezForc[2]"])  # deterministic
    assert not np.array_equal(a.log["MezForc[2]"], c.log["MezForc[2]"])  # the sensor's noise


def test_shipped_scenarios_by_name_from_anywhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sc = forcelab.load_scenario("default.yaml")
    assert sc.path == os.path.join(forcelab.asset_dir(), "scenarios", "default.yaml")
    assert forcelab.load_scenario("panda/integral.yaml").arm.model.endswith("panda.urdf")
    assert forcelab.load_scenario(SCENARIOS / "default.yaml").path == str(SCENARIOS / "default.yaml")
    # keep_events: the original law's event gains stay with a controller.type override.
    kept = forcelab.load_scenario("force_steps.yaml", set={"controller.type": "pi"},
                                  keep_events=True)
    dropped = forcelab.load_scenario("force_steps.yaml", set={"controller.type": "pi"})
    assert kept.keep_events and not dropped.keep_events
    assert len(kept["events"]) == len(dropped["events"]) == 2  # a switch event stays either way

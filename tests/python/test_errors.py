"""Every error the module raises, with its message: invalid input is forcelab.ScenarioError with
the command line's one line and its parts; the model's wrong arguments are ValueError."""

from __future__ import annotations

import numpy as np
import pytest

import forcelab
from conftest import SCENARIOS, cli

DEFAULT = SCENARIOS / "default.yaml"


def cli_message(*args: str) -> str:
    """The one line the program prints for invalid input (exit 2), without its "forcelab: "."""
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("forcelab: ")
    return lines[0][len("forcelab: "):]


def headless_message(tmp_path, scenario, *sets: str) -> str:
    args = [a for s in sets for a in ("--set", s)]
    return cli_message("--headless", "--scenario", str(scenario), "--out", str(tmp_path / "o"),
                       *args)


def test_a_value_out_of_range_is_the_clis_message(tmp_path):
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.load_scenario(DEFAULT, set={"surface.stiffness": -1})
    assert str(e.value) == headless_message(tmp_path, DEFAULT, "surface.stiffness=-1")
    assert e.value.key == "surface.stiffness"
    assert e.value.file == str(DEFAULT)
    assert e.value.override == "surface.stiffness=-1"
    assert e.value.found is not None and "-1" in e.value.found
    assert e.value.allowed is not None and "N/m" in e.value.allowed
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "o").exists()  # the CLI wrote nothing either


def test_a_bad_line_in_the_file_names_it(tmp_path, scenario_file):
    path = scenario_file("duration: 2.0\nrates: {control: 300}\nsurface: {stiffnes: 1.0e4}\n")
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.run(path)
    assert str(e.value) == headless_message(tmp_path, path)
    assert e.value.line == 3
    assert e.value.key == "surface.stiffnes"
    assert e.value.found is not None and e.value.allowed is not None


def test_an_unknown_override_key_and_a_bad_override(tmp_path):
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.load_scenario(DEFAULT, set={"surface.stifness": 1e5})
    assert str(e.value) == headless_message(tmp_path, DEFAULT, "surface.stifness=100000.0")
    assert str(e.value).startswith("--set surface.stifness=100000.0")
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.load_scenario(DEFAULT, set={"controller.gains.Kv[9]": 1})
    assert str(e.value) == headless_message(tmp_path, DEFAULT, "controller.gains.Kv[9]=1")
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.load_scenario(DEFAULT, set={"controller..type": "pi"})
    assert str(e.value) == headless_message(tmp_path, DEFAULT, "controller..type=pi")


def test_a_missing_file(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.run(missing)
    assert str(e.value) == headless_message(tmp_path, missing)
    assert e.value.file == str(missing)


def test_an_arm_that_does_not_load(tmp_path, scenario_file):
    path = scenario_file("arm: {model: no_such_arm.urdf}\n")
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.run(path)
    assert str(e.value) == headless_message(tmp_path, path)
    assert e.value.key == "arm.model"
    path = scenario_file("arm: {model: assets/arms/ddarm2.urdf, tool_frame: no_link}\n", "t.yaml")
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.run(path)
    assert str(e.value) == headless_message(tmp_path, path)


def test_a_gain_the_strategy_does_not_have(tmp_path):
    sets = {"controller.type": "impedance", "controller.gains.Kfi": 3}
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.run(DEFAULT, set=sets)
    assert str(e.value) == headless_message(tmp_path, DEFAULT, "controller.type=impedance",
                                            "controller.gains.Kfi=3")


def test_an_override_value_python_cannot_write():
    with pytest.raises(TypeError, match="override value"):
        forcelab.load_scenario(DEFAULT, set={"seed": object()})


def test_a_key_the_scenario_does_not_have():
    sc = forcelab.load_scenario(DEFAULT)
    with pytest.raises(KeyError, match="found no 'stifness' in surface; allowed type, stiffness"):
        sc["surface.stifness"]
    with pytest.raises(KeyError, match="index 6 into arm.q0"):
        sc["arm.q0[6]"]
    with pytest.raises(AttributeError):
        sc.surface.stifness


def test_a_bad_sweep_spec(tmp_path):
    spec = tmp_path / "s.yaml"
    spec.write_text(f"scenario: {DEFAULT}\naxes:\n  surface.stiffness: [-5, -6]\n"
                    "  surface.damping: [10, 20]\nmap: {x: surface.stiffness, y: surface.damping}\n")
    with pytest.raises(forcelab.ScenarioError) as e:
        forcelab.sweep(spec)
    p = cli("sweep", str(spec), "--out", str(tmp_path / "o"), check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == "forcelab sweep: " + str(e.value)
    assert e.value.key == "axes.surface.stiffness" and e.value.line == 3
    with pytest.raises(ValueError, match="jobs: found -1"):
        forcelab.sweep(spec, jobs=-1)


def test_the_models_errors():
    with pytest.raises(ValueError, match="no_such.urdf") as e:
        forcelab.Model("no_such.urdf")
    assert "\n" not in str(e.value)
    with pytest.raises(ValueError, match="no_link"):
        forcelab.Model("assets/arms/ddarm2.urdf", tool_frame="no_link")
    m = forcelab.Model("assets/arms/ddarm2.urdf")
    q = np.zeros(6)
    with pytest.raises(ValueError, match=r"^q: found shape \(5,\); allowed \(6,\)$"):
        m.gravity(np.zeros(5))
    with pytest.raises(ValueError, match=r"^q: found shape \(6, 1\); allowed \(6,\)$"):
        m.mass_matrix(np.zeros((6, 1)))
    with pytest.raises(ValueError, match=r"^qd: found NaN at flat index 2; allowed finite numbers$"):
        m.rnea(q, np.array([0, 0, np.nan, 0, 0, 0]), q)
    with pytest.raises(ValueError, match="qdd: found an infinity at flat index 0"):
        m.rnea(q, q, np.array([np.inf, 0, 0, 0, 0, 0]))
    with pytest.raises(ValueError, match=r"^v: found shape \(3,\); allowed \(6,\)$"):
        m.task_inverse(q, np.zeros(3))
    with pytest.raises(ValueError, match=r"R_task_world: found shape \(9,\); allowed \(3, 3\)"):
        m.task_inverse(q, np.zeros(6), R_task_world=np.eye(3).ravel())
    with pytest.raises(ValueError, match="axes: found 'w'; allowed x y z rx ry rz"):
        m.task_inverse(q, np.zeros(6), axes=["x", "w"])
    with pytest.raises(ValueError, match="frame: found link 6; allowed 0..5"):
        m.fk(q, frame=6)
    with pytest.raises(ValueError, match="frame: found 'flange'"):
        m.fk(q, frame="flange")
    with pytest.raises(ValueError, match="could not convert string to float"):
        m.fk("not numbers")  # numpy's own message for what it cannot read as float64
    with pytest.raises(TypeError, match="missing required argument 'qdd'"):
        m.rnea(q, q)
    with pytest.raises(TypeError, match="unexpected keyword argument 'g'"):
        m.rnea(q, q, q, g=False)

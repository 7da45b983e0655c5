"""What a user writes, type-checked against the package's annotations and stubs by mypy --strict
(ctest Python.typing): the stubs must describe what the module returns."""

from typing import Any

import numpy as np
import numpy.typing as npt

import forcelab

run: forcelab.Run = forcelab.run("default.yaml", set={"duration": 1.0, "controller.type": "pi"})
steady: float = run.metrics["z"]["steady_error"]
force: npt.NDArray[Any] = run.log["TrueForc[2]"]
summary: dict[str, Any] = run.summary
sc: forcelab.Scenario = forcelab.load_scenario("default.yaml").with_(seed=2)
stiffness: float = sc["surface.stiffness"]
again: forcelab.Run = forcelab.run(sc, set={"surface.stiffness": 2e4})
m = forcelab.Model("assets/arms/ddarm2.urdf", tool_frame="tool_tip")
J: npt.NDArray[np.float64] = m.jacobian(np.zeros(6))
tau: npt.NDArray[np.float64] = m.rnea([0.0] * 6, np.zeros(6), np.zeros(6), gravity=False)
qd: npt.NDArray[np.float64] = m.task_inverse(np.zeros(6), np.ones(6), axes=["x", "y", "z"])
joints: int = m.joints
rows: list[dict[str, Any]] = forcelab.sweep("integral_kfi_kv.yaml", jobs=2, progress=lambda p: None)
laws: list[str] = [s["type"] for s in forcelab.strategies()]
try:
    forcelab.load_scenario("default.yaml", set={"surface.stiffness": -1})
except forcelab.ScenarioError as e:
    key: str | None = e.key
    line: int | None = e.line
suite: list[dict[str, Any]] = forcelab.test(["assets/scenarios"], jobs=2, filter="default*")
met: bool = run.passed and all(e["pass"] for e in run.expectations)

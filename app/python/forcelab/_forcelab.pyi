# Type stubs of forcelab's C++ part. The user's API is the package (forcelab/__init__.py, fully
# annotated); only Model is used from here directly.
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]

def asset_dir() -> str: ...
def _set_asset_dir(dir: str) -> None: ...
def _set_scenario_error(cls: type) -> None: ...
def resolve_input_path(path: str, folder: str) -> str: ...

class ScenarioHandle:
    path: str
    text: str
    overrides: list[str]
    keep_events: bool
    notices: list[str]
    def values(self) -> dict[str, Any]: ...
    def with_overrides(self, sets: Sequence[str], keep_events: bool) -> ScenarioHandle: ...

def load_scenario(path: str, sets: Sequence[str], keep_events: bool) -> ScenarioHandle: ...

class RunData:
    summary_json: str
    metrics_json: str
    passed: bool
    notices: list[str]
    rows: int
    joints: int
    def columns(self) -> dict[str, npt.NDArray[Any]]: ...
    def write(self, dir: str) -> None: ...

def run(scenario: ScenarioHandle) -> RunData: ...
def sweep(
    spec: str,
    sets: Sequence[str],
    jobs: int,
    progress: Callable[[dict[str, Any]], None] | None,
    progress_period: float,
) -> list[dict[str, Any]]: ...
def test(
    paths: Sequence[str],
    sets: Sequence[str],
    keep_events: bool,
    jobs: int,
    filter: str,
    out: str,
    keep_logs: bool,
) -> list[dict[str, Any]]: ...
def strategies() -> list[dict[str, Any]]: ...

class Model:
    """The controller's model of a serial arm, from a URDF (see help(forcelab.Model))."""

    def __init__(
        self,
        urdf_path: str,
        sensor_frame: str | None = None,
        tool_frame: str | None = None,
        tip_radius: float = 0.01,
    ) -> None: ...
    @property
    def joints(self) -> int: ...
    @property
    def path(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def sensor_frame(self) -> str: ...
    @property
    def tool_frame(self) -> str: ...
    @property
    def torque_limit(self) -> list[float]: ...
    @property
    def velocity_limit(self) -> list[float]: ...
    @property
    def notices(self) -> list[str]: ...
    def fk(self, q: ArrayLike, frame: str | int = "tool") -> F64:
        """world <- frame at q, 4 x 4 (frame: "tool", "sensor" or a link index)."""
    def jacobian(self, q: ArrayLike) -> F64:
        """The tool point's geometric Jacobian in the world frame, (6, joints)."""
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, gravity: bool = True) -> F64:
        """Inverse dynamics: D(q) qdd + h(q, qd) (+ g(q)), (joints,)."""
    def gravity(self, q: ArrayLike) -> F64:
        """Gravity torques g(q), (joints,)."""
    def mass_matrix(self, q: ArrayLike) -> F64:
        """Joint-space inertia D(q), (joints, joints)."""
    def task_inverse(
        self,
        q: ArrayLike,
        v: ArrayLike,
        R_task_world: ArrayLike | None = None,
        axes: Sequence[str] | None = None,
    ) -> F64:
        """Joint rates for the task twist v (6,) on `axes`, in the frame R_task_world."""

"""forcelab.Model against the C++ model's values (tests/python/model_values.cpp, computed straight
from control/model), and against the physics the model must obey."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import forcelab
from conftest import BUILD, SOURCE, program_env

VALUES = Path(os.environ.get("FORCELAB_MODEL_VALUES", BUILD / "bin" / "forcelab_model_values"))
ARMS = ["ddarm2.urdf", "panda.urdf"]


def poses(n: int, k: int = 4):
    """Random joint states near the middle of the range (the DD Arm's and Panda's limits)."""
    rng = np.random.default_rng(7 + n)
    for _ in range(k):
        yield (rng.uniform(-1.2, 1.2, n), rng.uniform(-1, 1, n), rng.uniform(-3, 3, n),
               rng.uniform(-0.3, 0.3, 6))


def cpp_values(urdf: Path, q, qd, qdd, v) -> dict:
    args = [repr(float(x)) for x in (*q, *qd, *qdd, *v)]
    p = subprocess.run([str(VALUES), str(urdf), *args], capture_output=True, text=True, check=True,
                       env=program_env())
    return {k: np.array(a) for k, a in json.loads(p.stdout).items()}


@pytest.mark.parametrize("arm", ARMS)
def test_the_model_equals_the_cpp_model(arm):
    urdf = SOURCE / "assets" / "arms" / arm
    m = forcelab.Model(str(urdf))
    n = m.joints
    assert n == (6 if arm == "ddarm2.urdf" else 7)
    for q, qd, qdd, v in poses(n):
        c = cpp_values(urdf, q, qd, qdd, v)
        # The same C++ code on the same doubles: equal to the last bit (printed with 17 digits),
        # so any difference is the binding's (order of elements, a transposed copy, a lost row).
        assert np.array_equal(m.fk(q), c["fk_tool"])
        assert np.array_equal(m.fk(q, frame="sensor"), c["fk_sensor"])
        assert np.array_equal(m.fk(q, frame=0), c["fk_link0"])
        assert np.array_equal(m.jacobian(q), c["jacobian"])
        assert np.array_equal(m.rnea(q, qd, qdd), c["rnea"][0])
        assert np.array_equal(m.rnea(q, qd, qdd, gravity=False), c["rnea_no_gravity"][0])
        assert np.array_equal(m.gravity(q), c["gravity"][0])
        assert np.array_equal(m.mass_matrix(q), c["mass_matrix"])
        assert np.array_equal(m.task_inverse(q, v), c["task_inverse"][0])


@pytest.mark.parametrize("arm", ARMS)
def test_the_model_obeys_its_physics(arm):
    m = forcelab.Model(f"assets/arms/{arm}")  # found through the asset folder
    n = m.joints
    for q, qd, qdd, v in poses(n):
        zero = np.zeros(n)
        M = m.mass_matrix(q)
        g = m.gravity(q)
        # tau = D qdd + h + g: with qd = 0 there is no h, so rnea is D qdd + g exactly up to the
        # recursion's rounding (1e-9 of torques of tens of N m).
        assert np.allclose(m.rnea(q, zero, qdd), M @ qdd + g, rtol=0, atol=1e-9)
        assert np.allclose(m.rnea(q, zero, zero), g, rtol=0, atol=1e-12)
        assert np.allclose(M, M.T, rtol=0, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(M) > 0)
        # Kinetic energy 0.5 qd^T D qd equals sum of the links' energies: checked through the
        # power balance d/dt of the work: qd . (rnea(q, qd, 0, no gravity)) = qd^T C qd, which for
        # a correct Coriolis term equals 0.5 qd^T Ddot qd (skew-symmetry of Ddot - 2C).
        h = 1e-6
        Ddot = (m.mass_matrix(q + h * qd) - m.mass_matrix(q - h * qd)) / (2 * h)
        coriolis = m.rnea(q, qd, zero, gravity=False)
        assert abs(qd @ coriolis - 0.5 * qd @ Ddot @ qd) < 1e-6 * (1 + abs(qd @ coriolis))
        # The Jacobian is the tool point's velocity: a central difference of fk along qd, to the
        # difference's truncation error (h^2 x the third derivative, about 1e-10 m/s here).
        J = m.jacobian(q)
        p = lambda x: m.fk(x)[:3, 3]  # noqa: E731
        assert np.allclose((p(q + h * qd) - p(q - h * qd)) / (2 * h), J[:3] @ qd, atol=1e-7)
        # The inverse Jacobian: J qd = v on every task axis (six joints: exact; seven: the
        # minimum-norm solution, still exact in the task space) away from singularities.
        assert np.allclose(J @ m.task_inverse(q, v), v, atol=1e-9)
        # A task frame rotated from the world: the same twist expressed in it.
        R = np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]])  # the table's task frame: +z down
        qd_task = m.task_inverse(q, v, R_task_world=R)
        Jt = np.vstack([R @ J[:3], R @ J[3:]])
        assert np.allclose(Jt @ qd_task, v, atol=1e-9)


def test_the_models_frames_and_limits():
    m = forcelab.Model("assets/arms/ddarm2.urdf")
    assert m.sensor_frame == "ft_sensor" and m.tool_frame == "tool_tip"
    assert len(m.joint_names) == 6 and len(m.torque_limit) == 6 and len(m.velocity_limit) == 6
    sc = forcelab.load_scenario("default.yaml")
    q0 = np.array(sc["arm.q0"])
    # The default start pose holds the tool 5 cm above the table's top face (README), pointing
    # down: the task frame's origin is the face's centre, 0.9 m out and 0.3 m up.
    X = m.fk(q0)
    assert np.allclose(X[:3, 3], [0.9, 0.0, 0.35], atol=1e-3)
    assert np.allclose(X[:3, 2], [0, 0, -1], atol=1e-3)
    # A list is taken as well as an array, and the results are new float64 arrays.
    assert m.gravity(list(q0)).dtype == np.float64
    assert m.gravity(q0.astype(np.float32)).shape == (6,)

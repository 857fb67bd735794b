"""URDF in: robots from example-robot-data agree with Pinocchio's own URDF loader on M and inverse dynamics."""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
from dynamics.helpers import assert_close

from physanim import dynamics as D
from physanim.models.importers import ModelImportError, import_model
from physanim.models.importers.frames import quaternion, rotation

pin = pytest.importorskip("pinocchio")


def _robot(file: str) -> Path:
    found = [f for f in metadata.distribution("example-robot-data").files or [] if f.name == file]
    if not found:
        pytest.skip(f"example-robot-data has no {file}")
    return Path(str(found[0].locate()))


@pytest.mark.parametrize("file", ["ur5_robot.urdf", "panda.urdf"])
def test_a_robot_agrees_with_pinocchio(file: str) -> None:
    path = _robot(file)
    imported = import_model("urdf", path.read_text(), path=path)
    model = imported.model
    pm = pin.buildModelFromUrdf(str(path))
    data = pm.createData()
    # our velocity i is Pinocchio's joint of that name (all 1-DOF here; revolute angles keep their values)
    P = np.zeros((pm.nv, model.nv))
    for i, n in enumerate(model.velocity_names()):
        P[pm.joints[pm.getJointId(n)].idx_v, i] = 1.0
    rng = np.random.default_rng(5)
    for _ in range(3):
        q, v, a = rng.uniform(-1.5, 1.5, model.nq), rng.normal(size=model.nv), rng.normal(size=model.nv)
        M = pin.crba(pm, data, P @ q)
        M = np.triu(M) + np.triu(M, 1).T
        assert_close(D.mass_matrix(model, q), P.T @ M @ P, 1e-8)
        tau = pin.rnea(pm, data, P @ q, P @ v, P @ a)
        assert_close(D.inverse_dynamics(model, q, v, a, passive=False), P.T @ tau, 1e-8)


def test_a_robot_stands_in_y_with_a_motor_per_joint() -> None:
    path = _robot("ur5_robot.urdf")
    imported = import_model("urdf", path.read_text(), path=path)
    model = imported.model
    assert model.gravity == pytest.approx((0.0, -9.81, 0.0))
    assert [a.joint for a in model.actuators] == model.velocity_names()
    assert model.actuators[0].upper == 150.0  # the shoulder's effort limit
    shoulder = D.body_poses(model, model.neutral_configuration())["shoulder_link"][0]
    assert shoulder == pytest.approx([0.0, 0.089159, 0.0])  # the file's z up is physanim's y
    assert any("mesh" in w for w in imported.warnings)


def test_an_unknown_joint_type_names_the_joint_and_line() -> None:
    text = _robot("ur5_robot.urdf").read_text().replace('type="revolute"', 'type="twisty"', 1)
    with pytest.raises(ModelImportError, match=r"line \d+: <joint name='shoulder_pan_joint'> has type 'twisty'"):
        import_model("urdf", text)


def test_a_truncated_urdf_names_line_and_column() -> None:
    text = _robot("ur5_robot.urdf").read_text()
    with pytest.raises(ModelImportError, match=r"malformed at line \d+, column \d+"):
        import_model("urdf", text[: len(text) // 3])


# a floating base under a massless root link (URDF's way of saying "free"), a leg below it
FLOATING = """<robot name="hopper3d">
  <link name="world"/>
  <joint name="base" type="floating"><parent link="world"/><child link="body"/></joint>
  <link name="body"><inertial><origin xyz="0.01 0 0.02" rpy="0.1 0.2 0.3"/><mass value="3"/>
    <inertia ixx="0.05" iyy="0.06" izz="0.04" ixy="0.001" ixz="0" iyz="0.002"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="body"/><child link="leg"/>
    <origin xyz="0 0.1 -0.1" rpy="0 0.3 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="40" velocity="5"/>
  </joint>
  <link name="leg"><inertial><origin xyz="0 0 -0.2"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.4"/><geometry><sphere radius="0.03"/></geometry></collision></link>
</robot>
"""


def test_a_floating_base_agrees_with_pinocchio(tmp_path: Path) -> None:
    path = tmp_path / "hopper3d.urdf"
    path.write_text(FLOATING)
    imported = import_model("urdf", FLOATING)
    model, up = imported.model, imported.up
    assert [b.joint.type for b in model.bodies] == ["free", "revolute"] and model.bodies[0].parent is None
    assert [c.name for c in model.bodies[1].contacts] == ["leg_foot0"]
    pm = pin.buildModelFromUrdf(str(path))
    data = pm.createData()
    assert pm.nv == 7
    rng = np.random.default_rng(2)
    for _ in range(3):
        q, v, a = rng.normal(size=model.nq), rng.normal(size=model.nv), rng.normal(size=model.nv)
        q[3:7] /= np.linalg.norm(q[3:7])
        # ours: frames' bases turned by up; Pinocchio's free-flyer: [x, y, z, qx, qy, qz, qw], body-frame twist
        R = up.T @ rotation(q[3:7]) @ up
        w, x, y, z = quaternion(R)
        qp = np.concatenate([up.T @ q[:3], [x, y, z, w], q[7:]])
        T = np.zeros((7, 7))
        T[:3, :3], T[3:6, 3:6], T[6, 6] = up.T, up.T, 1.0  # v_pinocchio = T v_ours
        M = pin.crba(pm, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        assert_close(D.mass_matrix(model, q), T.T @ M @ T, 1e-8)
        tau = pin.rnea(pm, data, qp, T @ v, T @ a)
        assert_close(D.inverse_dynamics(model, q, v, a, passive=False), T.T @ tau, 1e-8)

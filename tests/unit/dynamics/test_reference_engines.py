"""Agreement with MuJoCo and Pinocchio on every built-in model, to 1e-8.

Both engines are built from our model data (MuJoCo from the MJCF export, Pinocchio through its
API). MuJoCo runs with contact and joint limits off; damping and springs are exported, so they
are compared as they are. Pinocchio has no joint damping, so it is compared with passive=False.
"""

from __future__ import annotations

import numpy as np
import pytest

from physanim import dynamics as D
from physanim.models import Model

from .helpers import assert_close, random_state

pytest.importorskip("mujoco")
pytest.importorskip("pinocchio")

from .engines import MuJoCo, Pinocchio  # noqa: E402

TOL = 1e-8


def _samples(model: Model, seed: int) -> list:
    rng = np.random.default_rng(seed)
    return [(*random_state(model, rng), rng.normal(size=model.nv), 5 * rng.normal(size=model.nv)) for _ in range(3)]


def test_mujoco_forward_inverse_and_mass_matrix(model: Model) -> None:
    mj = MuJoCo(model)
    for q, v, a, tau in _samples(model, 11):
        T = mj.velocity_map(q)
        ours = D.forward_dynamics(model, q, v, tau)
        assert_close(mj.acceleration(q, v, ours), mj.forward(q, v, tau), TOL)
        assert_close(T @ D.inverse_dynamics(model, q, v, a), mj.inverse(q, v, a), TOL)
        assert_close(D.mass_matrix(model, q), T.T @ mj.mass_matrix(q) @ T, TOL)


def test_pinocchio_aba_rnea_crba(model: Model) -> None:
    pn = Pinocchio(model)
    for q, v, a, tau in _samples(model, 12):
        assert_close(D.forward_dynamics(model, q, v, tau, passive=False), pn.aba(q, v, tau), TOL)
        assert_close(D.inverse_dynamics(model, q, v, a, passive=False), pn.rnea(q, v, a), TOL)
        assert_close(D.mass_matrix(model, q), pn.crba(q), TOL)


def test_mujoco_sees_the_same_body_poses(model: Model) -> None:
    import mujoco

    mj = MuJoCo(model)
    q, v = random_state(model, np.random.default_rng(13))
    mj.set_state(q, v)
    mujoco.mj_kinematics(mj.m, mj.d)
    for name, (position, quaternion) in D.body_poses(model, q).items():
        k = mujoco.mj_name2id(mj.m, mujoco.mjtObj.mjOBJ_BODY, name)
        assert_close(position, mj.d.xpos[k], 1e-12)
        theirs = mj.d.xquat[k] * np.sign(mj.d.xquat[k][np.argmax(np.abs(mj.d.xquat[k]))])
        ours = quaternion * np.sign(quaternion[np.argmax(np.abs(quaternion))])
        assert_close(ours, theirs, 1e-9)


def test_mujoco_sees_the_same_contact_points(model: Model) -> None:
    import mujoco

    mj = MuJoCo(model)
    q, v = random_state(model, np.random.default_rng(14))
    mj.set_state(q, v)
    mujoco.mj_kinematics(mj.m, mj.d)
    for name, position in D.contact_points_world(model, q).items():
        k = mujoco.mj_name2id(mj.m, mujoco.mjtObj.mjOBJ_GEOM, name)
        assert_close(position, mj.d.geom_xpos[k], 1e-12)

"""Bridges to the reference engines, built from our model data (test-only).

MuJoCo's model comes from our MJCF export; Pinocchio's is built joint by joint with its own API
(so the two bridges are independent of each other). Coordinates are mapped by joint name.
Conventions that differ from ours: Pinocchio stores quaternions [x, y, z, w]; MuJoCo's free
joint takes its linear velocity in the world frame (ours: body frame), so its velocities,
accelerations and forces are related to ours by T = diag(R, 1) at each free joint.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from physanim.models import Model, to_mjcf
from physanim.models.schema import inertia_matrix


def _rotation(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = quat / np.linalg.norm(quat)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def _parents_first(model: Model) -> list:
    done, order, pending = set(), [], list(model.bodies)
    while pending:
        rest = []
        for b in pending:
            if b.parent is None or b.parent in done:
                order.append(b)
                done.add(b.name)
            else:
                rest.append(b)
        pending = rest
    return order


def _dof_starts(model: Model) -> dict[str, tuple[int, int]]:
    out, iq, iv = {}, 0, 0
    for b in model.bodies:
        out[b.name] = (iq, iv)
        iq, iv = iq + b.joint.nq, iv + b.joint.nv
    return out


class MuJoCo:
    """MuJoCo's model of ours, contact and limits off, and the coordinate maps."""

    def __init__(self, model: Model):
        self.model = model
        self.m = mujoco.MjModel.from_xml_string(to_mjcf(model))
        self.m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT
        self.d = mujoco.MjData(self.m)
        self.qmap: list[tuple[int, int, int]] = []  # (our q index, mujoco q index, count)
        self.vmap: list[tuple[int, int, int]] = []
        self.free: list[tuple[int, int]] = []  # (our q index of the free joint, our v index)
        for b in model.bodies:
            iq, iv = _dof_starts(model)[b.name]
            j = b.joint
            names = [f"{b.joint_name}_{s}" for s in ("x", "y", "theta")] if j.type == "planar" else [b.joint_name]
            if j.type == "fixed":
                continue
            for k, name in enumerate(names):
                jid = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, name)
                nq_k, nv_k = (1, 1) if j.type == "planar" else (j.nq, j.nv)
                self.qmap.append((iq + k, int(self.m.jnt_qposadr[jid]), nq_k))
                self.vmap.append((iv + k, int(self.m.jnt_dofadr[jid]), nv_k))
            if j.type == "free":
                self.free.append((iq, iv))

    def qpos(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.m.nq)
        for ours, theirs, n in self.qmap:
            out[theirs: theirs + n] = q[ours: ours + n]
        return out

    def velocity_map(self, q: np.ndarray) -> np.ndarray:
        """T with v_mujoco = T v_ours (also tau_mujoco = T tau_ours, since T^-T = T)."""
        T = np.zeros((self.m.nv, self.model.nv))
        for ours, theirs, n in self.vmap:
            T[theirs: theirs + n, ours: ours + n] = np.eye(n)
        for iq, iv in self.free:
            _, theirs, _ = next(m for m in self.vmap if m[0] == iv)
            T[theirs: theirs + 3, iv: iv + 3] = _rotation(q[iq + 3: iq + 7])
        return T

    def acceleration(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Our accelerations as MuJoCo's qacc: T a + dT/dt v (at a free joint, R (w x v_body))."""
        out = self.velocity_map(q) @ a
        for iq, iv in self.free:
            _, theirs, _ = next(m for m in self.vmap if m[0] == iv)
            out[theirs: theirs + 3] += _rotation(q[iq + 3: iq + 7]) @ np.cross(v[iv + 3: iv + 6], v[iv: iv + 3])
        return out

    def set_state(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        T = self.velocity_map(q)
        self.d.qpos[:], self.d.qvel[:] = self.qpos(q), T @ v
        self.d.ctrl[:] = 0.0
        return T

    def forward(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """MuJoCo's qacc for our state and applied forces (in MuJoCo's coordinates)."""
        T = self.set_state(q, v)
        self.d.qfrc_applied[:] = T @ tau
        mujoco.mj_forward(self.m, self.d)
        return self.d.qacc.copy()

    def inverse(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """MuJoCo's qfrc_inverse (its coordinates) for our state and accelerations."""
        self.set_state(q, v)
        self.d.qfrc_applied[:] = 0.0
        self.d.qacc[:] = self.acceleration(q, v, a)
        mujoco.mj_inverse(self.m, self.d)
        return self.d.qfrc_inverse.copy()

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        self.set_state(q, np.zeros(self.model.nv))
        mujoco.mj_forward(self.m, self.d)
        M = np.zeros((self.m.nv, self.m.nv))
        mujoco.mj_fullM(self.m, self.d, M)
        return M


class Pinocchio:
    """Pinocchio's model of ours, built with its API: planar = PX, PY, RZ; ball = spherical; free = free-flyer."""

    def __init__(self, model: Model):
        self.model = model
        pm = pin.Model()
        pm.gravity = pin.Motion(np.array(model.gravity), np.zeros(3))
        frame_of: dict[str, tuple[int, pin.SE3]] = {}
        zero = pin.Inertia(0.0, np.zeros(3), np.zeros((3, 3)))
        self.joint_ids: dict[str, int] = {}
        for b in _parents_first(model):
            parent_joint, parent_place = frame_of[b.parent] if b.parent else (0, pin.SE3.Identity())
            j = b.joint
            origin = parent_place * pin.SE3(_rotation(np.array(j.quaternion)), np.array(j.position))
            if j.type == "fixed":
                frame_of[b.name] = (parent_joint, origin)
            elif j.type == "planar":
                jx = pm.addJoint(parent_joint, pin.JointModelPX(), origin, f"{b.joint_name}_x")
                pm.appendBodyToJoint(jx, zero, pin.SE3.Identity())
                jy = pm.addJoint(jx, pin.JointModelPY(), pin.SE3.Identity(), f"{b.joint_name}_y")
                pm.appendBodyToJoint(jy, zero, pin.SE3.Identity())
                jid = pm.addJoint(jy, pin.JointModelRZ(), pin.SE3.Identity(), f"{b.joint_name}_theta")
                self.joint_ids[b.joint_name] = jx
                frame_of[b.name] = (jid, pin.SE3.Identity())
            else:
                axis = np.array(j.axis)
                joint = {
                    "revolute": lambda: pin.JointModelRevoluteUnaligned(axis),  # noqa: B023 (called at once)
                    "prismatic": lambda: pin.JointModelPrismaticUnaligned(axis),  # noqa: B023
                    "ball": pin.JointModelSpherical,
                    "free": pin.JointModelFreeFlyer,
                }[j.type]()
                jid = pm.addJoint(parent_joint, joint, origin, b.joint_name)
                self.joint_ids[b.joint_name] = jid
                frame_of[b.name] = (jid, pin.SE3.Identity())
            if not b.massless:
                jid, place = frame_of[b.name]
                pm.appendBodyToJoint(jid, pin.Inertia(b.mass, np.array(b.com), inertia_matrix(b.inertia)), place)
        self.pm, self.data = pm, pm.createData()
        self.starts = _dof_starts(model)

    def _maps(self) -> tuple[list, list]:
        qmap, vmap = [], []
        for b in self.model.bodies:
            if b.joint.type == "fixed":
                continue
            iq, iv = self.starts[b.name]
            j = self.pm.joints[self.joint_ids[b.joint_name]]
            qmap.append((b.joint.type, iq, j.idx_q, b.joint.nq))
            vmap.append((iv, j.idx_v, b.joint.nv))
        return qmap, vmap

    def q(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.pm.nq)
        for kind, ours, theirs, n in self._maps()[0]:
            block = q[ours: ours + n].copy()
            if kind == "ball":
                block = block[[1, 2, 3, 0]]
            elif kind == "free":
                block[3:] = block[[4, 5, 6, 3]]
            out[theirs: theirs + n] = block
        return out

    def v(self, v: np.ndarray) -> np.ndarray:
        out = np.zeros(self.pm.nv)
        for ours, theirs, n in self._maps()[1]:
            out[theirs: theirs + n] = v[ours: ours + n]
        return out

    def v_back(self, x: np.ndarray) -> np.ndarray:
        out = np.zeros(self.model.nv)
        for ours, theirs, n in self._maps()[1]:
            out[ours: ours + n] = x[theirs: theirs + n]
        return out

    def rnea(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return self.v_back(pin.rnea(self.pm, self.data, self.q(q), self.v(v), self.v(a)))

    def aba(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return self.v_back(pin.aba(self.pm, self.data, self.q(q), self.v(v), self.v(tau)))

    def crba(self, q: np.ndarray) -> np.ndarray:
        M = pin.crba(self.pm, self.data, self.q(q))
        M = np.triu(M) + np.triu(M, 1).T
        P = np.array([self.v_back(col) for col in np.eye(self.pm.nv)]).T  # ours = P theirs
        return P @ M @ P.T

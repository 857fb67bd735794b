"""MuJoCo on the very file an imported model came from, with the states mapped through the import's
coordinate map (test-only). Armature is zeroed (physanim has none; MuJoCo adds it to M), contact,
limits and other constraints are off; damping and springs stay (both engines count them as passive)."""

from __future__ import annotations

import mujoco
import numpy as np

from physanim.models.importers import Imported
from physanim.models.importers.frames import quaternion, rotation


class FileMuJoCo:
    def __init__(self, m: mujoco.MjModel, imported: Imported):
        self.m, self.im = m, imported
        m.dof_armature[:] = 0.0
        m.opt.disableflags |= (mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT
                               | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self.d = mujoco.MjData(m)
        model = imported.model
        self.qn, self.vn = model.coordinate_names(), model.velocity_names()
        self.joints = [(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j), int(m.jnt_type[j]),
                        int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])) for j in range(m.njnt)]

    def _free(self, kind: int) -> bool:
        return kind == mujoco.mjtJoint.mjJNT_FREE

    def state(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """qpos, the velocity map T (v_mujoco = T v_ours) and dT/dt v (for accelerations)."""
        up = self.im.up
        qpos, T, bias = np.zeros(self.m.nq), np.zeros((self.m.nv, len(self.vn))), np.zeros(self.m.nv)
        for name, kind, qa, va in self.joints:
            ours = self.im.coordinates[name]
            if kind in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
                sign = self.im.signs.get(name, 1.0)  # ours = sign * (theirs - zero)
                qpos[qa] = sign * q[self.qn.index(ours)] + self.im.zeros[name]
                T[va, self.vn.index(ours)] = sign
                continue
            iq, iw = self.qn.index(f"{ours}_qw"), self.vn.index(f"{ours}_wx")
            R = rotation(q[iq:iq + 4])
            quat_at = qa + (3 if self._free(kind) else 0)
            qpos[quat_at:quat_at + 4] = quaternion(up.T @ R @ up)
            wa = va + (3 if self._free(kind) else 0)
            T[wa:wa + 3, iw:iw + 3] = up.T
            if self._free(kind):
                ix, iv = self.qn.index(f"{ours}_x"), self.vn.index(f"{ours}_vx")
                qpos[qa:qa + 3] = up.T @ q[ix:ix + 3]
                T[va:va + 3, iv:iv + 3] = up.T @ R
                bias[va:va + 3] = up.T @ R @ np.cross(v[iw:iw + 3], v[iv:iv + 3])
        return qpos, T, bias

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """MuJoCo's M in our velocities: T^T M T."""
        qpos, T, _ = self.state(q, np.zeros(len(self.vn)))
        self.d.qpos[:] = qpos
        mujoco.mj_forward(self.m, self.d)
        M = np.zeros((self.m.nv, self.m.nv))
        mujoco.mj_fullM(self.m, self.d, M)
        return T.T @ M @ T

    def inverse(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """MuJoCo's inverse dynamics in our generalized forces: T^T qfrc_inverse."""
        qpos, T, bias = self.state(q, v)
        self.d.qpos[:], self.d.qvel[:], self.d.qacc[:] = qpos, T @ v, T @ a + bias
        self.d.ctrl[:] = 0.0
        mujoco.mj_inverse(self.m, self.d)
        return T.T @ self.d.qfrc_inverse

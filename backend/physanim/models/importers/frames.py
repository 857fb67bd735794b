"""Rotations the importers need (quaternions [w, x, y, z]) and the choice of which way is up.

physanim's world is y up; MuJoCo's and URDF's are z up. An importer turns the basis of every
frame of the file (the world's and each body's) by one rotation `up` that takes the file's up
direction to +y: positions, axes and inertias are rotated, frame orientations conjugated. Joint
angles and slides keep their values; a free body's neutral pose stays upright.
"""

from __future__ import annotations

import numpy as np

Y = np.array([0.0, 1.0, 0.0])
# z up -> y up: a quarter turn about -x (z -> y, y -> -z); written out so the common case is exact
# a capsule or cylinder lies along MuJoCo's and URDF's z, physanim's y: this turn maps one to the other
Y_FROM_Z = np.array([np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0])
Z_TO_Y = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def rotation(quat: np.ndarray) -> np.ndarray:
    """The rotation matrix of a quaternion [w, x, y, z] (normalized first)."""
    w, x, y, z = np.asarray(quat, dtype=float) / np.linalg.norm(quat)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def quaternion(R: np.ndarray) -> np.ndarray:
    """A unit quaternion [w, x, y, z] of a rotation matrix, w >= 0 (Shepperd's method: stable at every angle)."""
    t = np.trace(R)
    k = int(np.argmax([t, R[0, 0], R[1, 1], R[2, 2]]))
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif k == 1:
        s = 2.0 * np.sqrt(1.0 + 2 * R[0, 0] - t)
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif k == 2:
        s = 2.0 * np.sqrt(1.0 + 2 * R[1, 1] - t)
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + 2 * R[2, 2] - t)
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return -q if q[0] < 0 else q


def up_rotation(gravity: np.ndarray | None) -> np.ndarray:
    """The rotation taking the file's up (against its gravity; +z without gravity) to +y.

    Gravity along -y (physanim's own MJCF export) gives the identity, so our files come back as they left."""
    g = np.zeros(3) if gravity is None else np.asarray(gravity, dtype=float)
    norm = float(np.linalg.norm(g))
    up = np.array([0.0, 0.0, 1.0]) if norm < 1e-12 else -g / norm
    if np.allclose(up, Y, atol=1e-12):
        return np.eye(3)
    if np.allclose(up, [0.0, 0.0, 1.0], atol=1e-12):
        return Z_TO_Y.copy()
    axis = np.cross(up, Y)
    s, c = float(np.linalg.norm(axis)), float(up @ Y)
    if s < 1e-12:  # up is -y: half a turn about x
        return np.diag([1.0, -1.0, -1.0])
    k = axis / s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * K + (1 - c) * K @ K


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The product a b of two quaternions [w, x, y, z]."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])

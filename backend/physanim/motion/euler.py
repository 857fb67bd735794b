"""Rotations as matrices, quaternions and Euler angles, on stacks of samples (numpy, no loops over samples).

BVH writes a rotation as angles about body axes applied in the order its channels list them:
`Zrotation Xrotation Yrotation` means R = Rz(a) Rx(b) Ry(c) (intrinsic, each about the axes the
previous ones turned). physanim writes ZXY: its planar figures pitch about z and walk along x, so the
middle angle, the one that locks at +-90 degrees, is the roll about the walking direction, which a
figure on its feet never reaches; z and y may turn any number of times.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from physanim.dynamics.api import rotations_to_quaternions

AXES = {"X": 0, "Y": 1, "Z": 2}


def quaternion_matrices(quat: np.ndarray) -> np.ndarray:
    """(N, 4) unit quaternions [w, x, y, z] -> (N, 3, 3) rotation matrices (child axes in parent coordinates)."""
    w, x, y, z = (quat / np.linalg.norm(quat, axis=-1, keepdims=True)).T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=-2)


def axis_rotations(axis: str, angle: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations by `angle` (N,) rad about the body axis 'X', 'Y' or 'Z'."""
    i = AXES[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros((len(angle), 3, 3))
    out[:, i, i] = 1.0
    out[:, j, j], out[:, j, k], out[:, k, j], out[:, k, k] = c, -s, s, c
    return out


def euler_matrices(order: Sequence[str], angles: np.ndarray) -> np.ndarray:
    """(N, 3, 3) product of rotations about the axes in `order` (e.g. 'ZXY') by angles (N, len(order)) rad."""
    out = np.tile(np.eye(3), (len(angles), 1, 1))
    for k, axis in enumerate(order):
        out = out @ axis_rotations(axis, angles[:, k])
    return out


def zxy_angles(R: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations -> (N, 3) angles (a, b, c) rad with R = Rz(a) Rx(b) Ry(c); a and c are unwrapped
    along the samples (no jumps of 2 pi), b is in [-pi/2, pi/2]."""
    b = np.arctan2(R[:, 2, 1], np.hypot(R[:, 2, 0], R[:, 2, 2]))  # not arcsin: exact near +-pi/2 too
    a = np.arctan2(-R[:, 0, 1], R[:, 1, 1])
    c = np.arctan2(-R[:, 2, 0], R[:, 2, 2])
    return np.stack([np.unwrap(a), b, np.unwrap(c)], axis=1)


def matrix_quaternions(R: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations -> (N, 4) unit quaternions [w, x, y, z], sign kept continuous along the samples
    (first with w >= 0)."""
    quat = rotations_to_quaternions(R)
    turned = np.einsum("ij,ij->i", quat[1:], quat[:-1]) < 0
    quat[1:] *= np.cumprod(np.where(turned, -1.0, 1.0))[:, None]
    return quat

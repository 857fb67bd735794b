"""Joint models: the transform across a joint, its motion subspace, and how its coordinates move.

Every link joint has a motion subspace S that is constant in the link's own frame, so the
velocity-product term c_J is zero (Featherstone, RBDA ch. 4). Quaternions are [w, x, y, z]; a
ball or free joint's angular velocity is in the body frame, as is a free joint's linear velocity
of the body origin.
"""

from __future__ import annotations

from typing import Any

import casadi as ca

from physanim.dynamics.articulation import Link
from physanim.dynamics.spatial import (
    ZERO3,
    Motion,
    Scalar,
    Transform,
    matvec,
    rotation_about,
    rotation_from_quaternion,
    transpose,
    vscale,
)

_E = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def entries(x: Any, n: int | None = None) -> list[Scalar]:
    """The elements of a CasADi column (or a sequence) as a list of scalars."""
    if isinstance(x, (list, tuple)):
        return list(x)
    n = x.numel() if n is None else n
    return [x[i] for i in range(n)]


def subspace(link: Link) -> list[Motion]:
    """Columns of the motion subspace S, in the link frame, one per velocity of the joint."""
    if link.kind == "revolute":
        return [(link.axis, ZERO3)]
    if link.kind == "prismatic":
        return [(ZERO3, link.axis)]
    if link.kind == "ball":
        return [(e, ZERO3) for e in _E]
    return [(ZERO3, e) for e in _E] + [(e, ZERO3) for e in _E]  # free: v = [linear, angular]


def joint_transform(link: Link, q: list[Scalar]) -> Transform:
    """Transform from the joint frame (at zero coordinates) to the moved link frame."""
    qj = q[link.q_index: link.q_index + link.nq]
    if link.kind == "revolute":
        return Transform(transpose(rotation_about(link.axis, ca.cos(qj[0]), ca.sin(qj[0]))), ZERO3)
    if link.kind == "prismatic":
        return Transform(_E, vscale(qj[0], link.axis))
    if link.kind == "ball":
        return Transform(transpose(rotation_from_quaternion(*qj)), ZERO3)
    return Transform(transpose(rotation_from_quaternion(*qj[3:7])), tuple(qj[0:3]))


def link_transform(link: Link, q: list[Scalar]) -> Transform:
    """Parent link frame -> link frame."""
    return link.placement.then(joint_transform(link, q))


def quaternion_rate(quat: list[Scalar], w: list[Scalar]) -> list[Scalar]:
    """d/dt of a quaternion turning with angular velocity w given in the rotated (body) frame: q (x) [0, w] / 2."""
    qw, qx, qy, qz = quat
    wx, wy, wz = w
    return [
        0.5 * (-qx * wx - qy * wy - qz * wz),
        0.5 * (qw * wx + qy * wz - qz * wy),
        0.5 * (qw * wy - qx * wz + qz * wx),
        0.5 * (qw * wz + qx * wy - qy * wx),
    ]


def configuration_rate(links: tuple[Link, ...], nq: int, q: list[Scalar], v: list[Scalar]) -> list[Scalar]:
    """dq/dt from the velocity v (they differ only at ball and free joints)."""
    qdot: list[Scalar] = [0.0] * nq
    for lk in links:
        iq, iv = lk.q_index, lk.v_index
        if lk.kind in ("revolute", "prismatic"):
            qdot[iq] = v[iv]
        elif lk.kind == "ball":
            qdot[iq: iq + 4] = quaternion_rate(q[iq: iq + 4], v[iv: iv + 3])
        else:
            R = rotation_from_quaternion(*q[iq + 3: iq + 7])
            qdot[iq: iq + 3] = list(matvec(R, tuple(v[iv: iv + 3])))
            qdot[iq + 3: iq + 7] = quaternion_rate(q[iq + 3: iq + 7], v[iv + 3: iv + 6])
    return qdot


def normalize_quaternions(links: tuple[Link, ...], q: list[Scalar]) -> list[Scalar]:
    """Project each quaternion of q back onto the unit sphere (after an integration step)."""
    q = list(q)
    for lk in links:
        if lk.kind in ("ball", "free"):
            i = lk.q_index + (3 if lk.kind == "free" else 0)
            n = ca.sqrt(q[i] ** 2 + q[i + 1] ** 2 + q[i + 2] ** 2 + q[i + 3] ** 2)
            q[i: i + 4] = [q[i + k] / n for k in range(4)]
    return q

"""Inverse dynamics by the recursive Newton-Euler algorithm (Featherstone, RBDA table 5.1)."""

from __future__ import annotations

from physanim.dynamics.articulation import Articulation
from physanim.dynamics.joints import subspace
from physanim.dynamics.kinematics import joint_velocity, link_transforms
from physanim.dynamics.spatial import (
    ZERO3,
    Force,
    Scalar,
    cross_force,
    cross_motion,
    dot6,
    madd6,
    msub6,
    vneg,
)


def rnea(
    art: Articulation, q: list[Scalar], v: list[Scalar], a: list[Scalar], f_ext: list[Force | None] | None = None
) -> list[Scalar]:
    """Generalized forces tau = M(q) a + C(q, v) v + g(q) - J^T f_ext, without passive joint forces.

    f_ext: per link, an external force in the link frame (or None).
    """
    X = link_transforms(art, q)
    gravity = (ZERO3, vneg(art.gravity))  # the base accelerates up at g instead of pulling every body down
    vel, acc, force = [], [], []
    for i, lk in enumerate(art.links):
        vJ = joint_velocity(art, i, v)
        aJ = joint_velocity(art, i, a)
        if lk.parent < 0:
            vi, ai = vJ, madd6(X[i].motion(gravity), aJ)  # v x vJ vanishes when v = vJ
        else:
            vi = madd6(X[i].motion(vel[lk.parent]), vJ)
            ai = madd6(madd6(X[i].motion(acc[lk.parent]), aJ), cross_motion(vi, vJ))
        fi = madd6(lk.inertia.apply(ai), cross_force(vi, lk.inertia.apply(vi)))
        if f_ext is not None and f_ext[i] is not None:
            fi = msub6(fi, f_ext[i])
        vel.append(vi)
        acc.append(ai)
        force.append(fi)
    tau: list[Scalar] = [0.0] * art.nv
    for i in reversed(range(len(art.links))):
        lk = art.links[i]
        for k, s in enumerate(subspace(lk)):
            tau[lk.v_index + k] = dot6(s, force[i])
        if lk.parent >= 0:
            force[lk.parent] = madd6(force[lk.parent], X[i].force_transpose(force[i]))
    return tau


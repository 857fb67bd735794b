"""Forward dynamics by the articulated-body algorithm (Featherstone, RBDA table 7.1), O(n)."""

from __future__ import annotations

from physanim.dynamics.articulation import Articulation
from physanim.dynamics.inertia import ArticulatedInertia
from physanim.dynamics.joints import subspace
from physanim.dynamics.kinematics import joint_velocity, link_transforms
from physanim.dynamics.linalg import spd_inverse, spd_solve
from physanim.dynamics.spatial import (
    ZERO3,
    ZERO_MOTION,
    Force,
    Scalar,
    cross_force,
    cross_motion,
    dot6,
    madd6,
    msub6,
    mul,
    scale6,
    sub,
    total,
    vneg,
)


def aba(
    art: Articulation, q: list[Scalar], v: list[Scalar], tau: list[Scalar], f_ext: list[Force | None] | None = None
) -> list[Scalar]:
    """Accelerations qdd with M(q) qdd + C(q, v) v + g(q) = tau + J^T f_ext (no passive joint forces here).

    f_ext: per link, an external force in the link frame (or None).
    """
    links = art.links
    X = link_transforms(art, q)
    vel, bias_acc = [], []
    IA: list[ArticulatedInertia] = []
    pA: list[Force] = []
    for i, lk in enumerate(links):
        vJ = joint_velocity(art, i, v)
        vi = vJ if lk.parent < 0 else madd6(X[i].motion(vel[lk.parent]), vJ)
        vel.append(vi)
        bias_acc.append(ZERO_MOTION if lk.parent < 0 else cross_motion(vi, vJ))
        IA.append(lk.inertia.articulated())
        p = cross_force(vi, lk.inertia.apply(vi))
        if f_ext is not None and f_ext[i] is not None:
            p = msub6(p, f_ext[i])
        pA.append(p)

    U: list[list[Force]] = [[] for _ in links]
    u: list[list[Scalar]] = [[] for _ in links]
    D: list[list[list[Scalar]]] = [[] for _ in links]
    for i in reversed(range(len(links))):
        lk = links[i]
        S = subspace(lk)
        U[i] = [IA[i].apply(s) for s in S]
        D[i] = [[dot6(S[r], U[i][c]) for c in range(len(S))] for r in range(len(S))]
        u[i] = [sub(tau[lk.v_index + k], dot6(S[k], pA[i])) for k in range(len(S))]
        if lk.parent < 0:
            continue
        Dinv = [[1.0 / D[i][0][0]]] if len(S) == 1 else spd_inverse(D[i])
        Ia = IA[i].minus_outer(U[i], Dinv)
        Dinv_u = [total([mul(Dinv[r][c], u[i][c]) for c in range(len(S))]) for r in range(len(S))]
        pa = madd6(pA[i], Ia.apply(bias_acc[i]))
        for k in range(len(S)):
            pa = madd6(pa, scale6(Dinv_u[k], U[i][k]))
        IA[lk.parent] = IA[lk.parent] + Ia.to_parent(X[i])
        pA[lk.parent] = madd6(pA[lk.parent], X[i].force_transpose(pa))

    gravity = (ZERO3, vneg(art.gravity))
    acc = []
    qdd: list[Scalar] = [0.0] * art.nv
    for i, lk in enumerate(links):
        S = subspace(lk)
        a_in = madd6(X[i].motion(gravity if lk.parent < 0 else acc[lk.parent]), bias_acc[i])
        rhs = [sub(u[i][k], dot6(a_in, U[i][k])) for k in range(len(S))]
        qi = [rhs[0] / D[i][0][0]] if len(S) == 1 else spd_solve(D[i], rhs)
        ai = a_in
        for k in range(len(S)):
            qdd[lk.v_index + k] = qi[k]
            ai = madd6(ai, scale6(qi[k], S[k]))
        acc.append(ai)
    return qdd

"""The joint-space mass matrix by the composite-rigid-body algorithm (Featherstone, RBDA table 6.2)."""

from __future__ import annotations

from physanim.dynamics.articulation import Articulation
from physanim.dynamics.joints import subspace
from physanim.dynamics.kinematics import link_transforms
from physanim.dynamics.spatial import Scalar, dot6


def crba(art: Articulation, q: list[Scalar]) -> list[list[Scalar]]:
    """M(q) as nested lists (nv x nv, symmetric; entries of unrelated branches are exact zeros)."""
    X = link_transforms(art, q)
    composite = [lk.inertia for lk in art.links]
    for i in reversed(range(len(art.links))):
        p = art.links[i].parent
        if p >= 0:
            composite[p] = composite[p] + composite[i].to_parent(X[i])
    M: list[list[Scalar]] = [[0.0] * art.nv for _ in range(art.nv)]
    for i, lk in enumerate(art.links):
        S = subspace(lk)
        F = [composite[i].apply(s) for s in S]  # forces that accelerate the subtree along each column of S
        for k in range(len(S)):
            for m in range(len(S)):
                M[lk.v_index + k][lk.v_index + m] = dot6(S[m], F[k])
        j = i
        while art.links[j].parent >= 0:
            F = [X[j].force_transpose(f) for f in F]
            j = art.links[j].parent
            Sj = subspace(art.links[j])
            for k in range(len(S)):
                for m in range(len(Sj)):
                    value = dot6(Sj[m], F[k])
                    M[lk.v_index + k][art.links[j].v_index + m] = value
                    M[art.links[j].v_index + m][lk.v_index + k] = value
    return M

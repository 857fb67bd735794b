"""Mechanical energy, for conservation checks and for energy-based objectives."""

from __future__ import annotations

from physanim.dynamics.articulation import Articulation
from physanim.dynamics.kinematics import link_transforms, link_velocities, world_transforms
from physanim.dynamics.spatial import Scalar, dot, dot6, mul, sub, total, vscale


def kinetic_energy(art: Articulation, q: list[Scalar], v: list[Scalar]) -> Scalar:
    """T = 1/2 sum_i v_i . I_i v_i over links (J)."""
    vel = link_velocities(art, link_transforms(art, q), v)
    return total([mul(0.5, dot6(vi, lk.inertia.apply(vi))) for lk, vi in zip(art.links, vel, strict=True)])


def potential_energy(art: Articulation, q: list[Scalar]) -> Scalar:
    """V = -sum m g . c (gravity, relative to the world origin) + sum k (q - rest)^2 / 2 (joint springs) (J)."""
    X0 = world_transforms(art, link_transforms(art, q))
    terms = []
    for lk, T in zip(art.links, X0, strict=True):
        m = lk.inertia.m
        if m > 0:
            com = T.point_inverse(vscale(1.0 / m, lk.inertia.h))
            terms.append(mul(-m, dot(art.gravity, com)))
    for s in art.springs:
        stretch = sub(q[s.q_index], s.rest)
        terms.append(mul(0.5 * s.stiffness, mul(stretch, stretch)))
    return total(terms)

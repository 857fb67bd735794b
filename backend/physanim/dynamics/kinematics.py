"""Forward kinematics: link transforms and twists, world poses of bodies, contact points."""

from __future__ import annotations

from physanim.dynamics.articulation import Articulation
from physanim.dynamics.joints import link_transform, subspace
from physanim.dynamics.spatial import (
    ZERO_MOTION,
    Mat3,
    Motion,
    Scalar,
    Transform,
    cross,
    madd6,
    mattvec,
    scale6,
    transpose,
    vadd,
)


def link_transforms(art: Articulation, q: list[Scalar]) -> list[Transform]:
    """Parent link frame -> link frame, for every link."""
    return [link_transform(lk, q) for lk in art.links]


def world_transforms(art: Articulation, X: list[Transform]) -> list[Transform]:
    """World frame -> link frame, for every link, from the parent-to-link transforms X."""
    X0: list[Transform] = []
    for lk, Xi in zip(art.links, X, strict=True):
        X0.append(Xi if lk.parent < 0 else X0[lk.parent].then(Xi))
    return X0


def joint_velocity(art: Articulation, i: int, v: list[Scalar]) -> Motion:
    """S_i v_i: the twist across joint i, in link i's frame."""
    lk = art.links[i]
    vJ = ZERO_MOTION
    for k, s in enumerate(subspace(lk)):
        vJ = madd6(vJ, scale6(v[lk.v_index + k], s))
    return vJ


def link_velocities(art: Articulation, X: list[Transform], v: list[Scalar]) -> list[Motion]:
    """Twist of every link in its own frame."""
    out: list[Motion] = []
    for i, lk in enumerate(art.links):
        vJ = joint_velocity(art, i, v)
        out.append(vJ if lk.parent < 0 else madd6(X[i].motion(out[lk.parent]), vJ))
    return out


def body_poses(art: Articulation, q: list[Scalar]) -> dict[str, tuple[tuple, Mat3]]:
    """For each body: (origin in the world, rotation matrix whose columns are the body axes in the world)."""
    X0 = world_transforms(art, link_transforms(art, q))
    poses = {}
    for name, frame in art.bodies.items():
        to_body = frame.placement if frame.link < 0 else X0[frame.link].then(frame.placement)
        poses[name] = (to_body.r, transpose(to_body.E))
    return poses


def contact_points(art: Articulation, q: list[Scalar], v: list[Scalar]) -> list[tuple[tuple, tuple]]:
    """For each contact site: (position, velocity), both in the world frame."""
    X = link_transforms(art, q)
    X0 = world_transforms(art, X)
    vel = link_velocities(art, X, v)
    out = []
    for c in art.contacts:
        T, (w, vo) = X0[c.link], vel[c.link]
        out.append((T.point_inverse(c.point), mattvec(T.E, vadd(vo, cross(w, c.point)))))
    return out

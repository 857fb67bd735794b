"""From a Model (data a person writes) to an Articulation (what the algorithms walk).

The articulation is Featherstone's kinematic tree of *links*, each with one moving joint:
- bodies welded to their parent by a fixed joint are lumped into the parent's link (their
  inertia added, their frame remembered for display and contact points);
- a planar joint becomes three links in a row, slide x, slide y, hinge z, the first two
  massless: every joint then has a constant motion subspace in its own frame (c_J = 0);
- revolute, prismatic, ball and free joints map one to one.
Links are numbered parents first (lambda(i) < i). Coordinates keep the model's order, so each
link carries the index of its first q and v entry. Constants are Python floats.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from physanim.dynamics.inertia import RigidInertia, sym3
from physanim.dynamics.spatial import Transform, Vec3, rotation_from_quaternion, transpose
from physanim.models.schema import Body, Model, inertia_matrix

LinkKind = Literal["revolute", "prismatic", "ball", "free"]
LINK_NQ = {"revolute": 1, "prismatic": 1, "ball": 4, "free": 7}
LINK_NV = {"revolute": 1, "prismatic": 1, "ball": 3, "free": 6}
_ZERO_INERTIA = RigidInertia(0.0, (0.0, 0.0, 0.0), sym3(0.0, 0.0, 0.0, 0.0, 0.0, 0.0))


@dataclass(frozen=True)
class Link:
    name: str
    parent: int  # -1: the world
    kind: LinkKind
    axis: Vec3
    placement: Transform  # parent link frame -> this joint's frame, at zero joint coordinates
    q_index: int
    v_index: int
    inertia: RigidInertia  # of this link's body and every body welded to it, in the link frame

    @property
    def nq(self) -> int:
        return LINK_NQ[self.kind]

    @property
    def nv(self) -> int:
        return LINK_NV[self.kind]


@dataclass(frozen=True)
class BodyFrame:
    link: int  # -1: welded to the world
    placement: Transform  # link frame -> body frame


@dataclass(frozen=True)
class ContactSite:
    name: str
    body: str
    link: int
    point: Vec3  # in the link frame


@dataclass(frozen=True)
class Spring:
    q_index: int
    v_index: int
    stiffness: float
    rest: float


@dataclass(frozen=True)
class Drive:
    """An actuator as the dynamics see it: tau[v_index] += gear * clip(u, lower, upper)."""

    v_index: int
    gear: float
    lower: float
    upper: float


@dataclass(frozen=True)
class Articulation:
    name: str
    links: tuple[Link, ...]
    bodies: dict[str, BodyFrame]
    contacts: tuple[ContactSite, ...]
    gravity: Vec3
    nq: int
    nv: int
    damping: tuple[float, ...]  # per v entry
    springs: tuple[Spring, ...]
    drives: tuple[Drive, ...]

    @property
    def nu(self) -> int:
        return len(self.drives)


def build_articulation(model: Model) -> Articulation:
    """The articulation of a model (Figure.of builds it once per model content)."""
    q_start, v_start, nq, nv = {}, {}, 0, 0
    for b in model.bodies:  # coordinates in the model's order
        q_start[b.name], v_start[b.name] = nq, nv
        nq, nv = nq + b.joint.nq, nv + b.joint.nv

    links: list[Link] = []
    inertias: list[RigidInertia] = []
    frames: dict[str, BodyFrame] = {}

    def add_link(name: str, parent: int, kind: LinkKind, axis: Vec3, placement: Transform, iq: int, iv: int) -> int:
        links.append(Link(name, parent, kind, axis, placement, iq, iv, _ZERO_INERTIA))
        inertias.append(_ZERO_INERTIA)
        return len(links) - 1

    for b in _parents_first(model):
        j = b.joint
        parent = frames[b.parent] if b.parent else BodyFrame(-1, Transform())
        to_joint = parent.placement.then(_placement(j.position, j.quaternion))
        iq, iv = q_start[b.name], v_start[b.name]
        if j.type == "fixed":
            frames[b.name] = BodyFrame(parent.link, to_joint)
        elif j.type == "planar":
            x = add_link(f"{b.name}.x", parent.link, "prismatic", (1.0, 0.0, 0.0), to_joint, iq, iv)
            y = add_link(f"{b.name}.y", x, "prismatic", (0.0, 1.0, 0.0), Transform(), iq + 1, iv + 1)
            theta = add_link(b.name, y, "revolute", (0.0, 0.0, 1.0), Transform(), iq + 2, iv + 2)
            frames[b.name] = BodyFrame(theta, Transform())
        else:
            kind: LinkKind = j.type  # type: ignore[assignment]
            link = add_link(b.name, parent.link, kind, tuple(j.axis), to_joint, iq, iv)
            frames[b.name] = BodyFrame(link, Transform())
        frame = frames[b.name]
        if frame.link >= 0 and not b.massless:
            inertia = RigidInertia.from_com(b.mass, tuple(b.com), _mat3(inertia_matrix(b.inertia)))
            inertias[frame.link] = inertias[frame.link] + inertia.to_parent(frame.placement)

    links = [Link(lk.name, lk.parent, lk.kind, lk.axis, lk.placement, lk.q_index, lk.v_index, _floats(inertias[i]))
             for i, lk in enumerate(links)]
    contacts = tuple(
        ContactSite(c.name, b.name, frames[b.name].link, frames[b.name].placement.point_inverse(tuple(c.position)))
        for b in model.bodies
        for c in b.contacts
        if frames[b.name].link >= 0  # a point welded to the world never moves
    )
    damping = [0.0] * nv
    springs, drives = [], []
    for b in model.bodies:
        damping[v_start[b.name]: v_start[b.name] + b.joint.nv] = [b.joint.damping] * b.joint.nv
        if b.joint.stiffness > 0:
            springs.append(Spring(q_start[b.name], v_start[b.name], b.joint.stiffness, b.joint.rest))
    joint_body = {b.joint_name: b for b in model.bodies}
    for a in model.actuators:
        drives.append(Drive(v_start[joint_body[a.joint].name] + a.dof, a.gear, a.lower, a.upper))
    return Articulation(model.name, tuple(links), {b.name: frames[b.name] for b in model.bodies}, contacts,
                        tuple(model.gravity), nq, nv, tuple(damping), tuple(springs), tuple(drives))


def _parents_first(model: Model) -> list[Body]:
    done: set[str] = set()
    order: list[Body] = []
    pending = list(model.bodies)
    while pending:  # the schema guarantees a tree, so every pass places at least one body
        rest = []
        for b in pending:
            if b.parent is None or b.parent in done:
                order.append(b)
                done.add(b.name)
            else:
                rest.append(b)
        pending = rest
    return order


def _placement(position: tuple[float, ...], quaternion: tuple[float, ...]) -> Transform:
    """Parent frame -> a frame at `position` turned by `quaternion` (both given in the parent)."""
    if tuple(quaternion) == (1.0, 0.0, 0.0, 0.0):
        E = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    else:
        E = transpose(rotation_from_quaternion(*(float(x) for x in quaternion)))
    return Transform(_mat3(np.array(E)), tuple(float(x) for x in position))


def _mat3(m: np.ndarray) -> tuple:
    return tuple(tuple(float(x) for x in row) for row in np.asarray(m, dtype=float))


def body_alone(art: Articulation, model: Model, body: str) -> Articulation:
    """The articulation with every link massless but for `body`'s own inertia (its share of its link's lumped
    inertia). Inverse dynamics is linear in the inertias, so its inverse dynamics (no passive or external
    forces) is that body's part of the whole figure's: the mass of a body scaled by s adds (s - 1) times it."""
    b = model.body(body)
    frame = art.bodies[body]
    own = _ZERO_INERTIA if b.massless else _floats(
        RigidInertia.from_com(b.mass, tuple(b.com), _mat3(inertia_matrix(b.inertia))).to_parent(frame.placement))
    links = tuple(replace(lk, inertia=own if i == frame.link else _ZERO_INERTIA) for i, lk in enumerate(art.links))
    return replace(art, links=links)


def _floats(inertia: RigidInertia) -> RigidInertia:
    """Round-off zeros of a lumped inertia stay exact zeros, so they fold away in expressions."""
    clean = lambda x: 0.0 if abs(float(x)) < 1e-300 else float(x)  # noqa: E731
    return RigidInertia(clean(inertia.m), tuple(clean(x) for x in inertia.h),
                        tuple(tuple(clean(x) for x in row) for row in inertia.Ibar))

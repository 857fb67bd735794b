"""The plant a closed loop drives: one Model (several objects merged into one forest of bodies) and
the forces of its environment and of its coordination rules, all as symbols.

Force terms give world-frame spatial forces [moment about the world origin; force] per body
(6 x n_bodies), which the articulated-body algorithm takes as external forces:
- ResistiveDrag: a slender segment in a viscous fluid (resistive-force theory, Gray & Hancock
  1955): force per unit length -(c_t v_t + c_n v_n) for velocity components along and across
  the segment; integrated exactly over a straight segment (linear drag), plus the moment of
  the normal drag of its rotation, -c_n L^3 / 12 (omega_n).
- PointSpring: a spring-damper between two body points (a grasp, a carried object's handle).
- Separation: a one-sided spring pushing points apart when they come closer than a radius.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import casadi as ca
import numpy as np

from physanim.control.controller import Parameter
from physanim.dynamics import functions as fn
from physanim.dynamics.articulation import Articulation, articulation
from physanim.dynamics.forces import actuator_forces
from physanim.dynamics.joints import entries
from physanim.models.schema import Model

Point = tuple[str, tuple[float, float, float]]  # (body name, point in the body frame, m)


def merge_models(parts: Mapping[str, Model], *, name: str = "scene") -> Model:
    """One model of several: every body, joint and actuator name gets its part's prefix ('left.upper')."""
    bodies, actuators, gravity = [], [], None
    for prefix, model in parts.items():
        gravity = gravity or model.gravity
        for b in model.bodies:
            joint = b.joint.model_copy(update={"name": f"{prefix}.{b.joint_name}"})
            bodies.append(b.model_copy(update={"name": f"{prefix}.{b.name}", "joint": joint,
                                               "parent": None if b.parent is None else f"{prefix}.{b.parent}"}))
        actuators += [a.model_copy(update={"name": f"{prefix}.{a.name}", "joint": f"{prefix}.{a.joint}"})
                      for a in model.actuators]
    planar = all(m.planar for m in parts.values())
    return Model(name=name, planar=planar, gravity=gravity or (0.0, -9.81, 0.0), bodies=bodies, actuators=actuators)


@dataclass
class Plant:
    """A model with the external force terms acting on it."""

    model: Model
    forces: list[ForceTerm] = field(default_factory=list)

    @cached_property
    def art(self) -> Articulation:
        return articulation(self.model)

    @cached_property
    def body_index(self) -> dict[str, int]:
        return {b.name: k for k, b in enumerate(self.model.bodies)}

    def parameters(self) -> list[Parameter]:
        return [p for term in self.forces for p in term.parameters]

    def point(self, q: ca.SX, v: ca.SX, point: Point) -> tuple[ca.SX, ca.SX]:
        """World position and velocity of a body point (q, v: the plant's own symbols, not expressions)."""
        body, offset = point
        k = self.body_index[body]
        pos, rot = fn.kinematics_function(self.art)(q)
        R = ca.reshape(rot[:, k], 3, 3).T  # rows of R were stored one after the other
        p = pos[:, k] + R @ ca.DM(offset)
        return p, ca.jtimes(p, q, self.qdot(q, v))

    def frame(self, q: ca.SX, v: ca.SX, body: str) -> tuple[ca.SX, ca.SX]:
        """Rotation matrix of a body and its angular velocity, world frame."""
        k = self.body_index[body]
        R = ca.reshape(fn.kinematics_function(self.art)(q)[1][:, k], 3, 3).T
        Rdot = ca.reshape(ca.jtimes(ca.vec(R), q, self.qdot(q, v)), 3, 3)
        W = Rdot @ R.T
        return R, ca.vertcat(W[2, 1], W[0, 2], W[1, 0])

    def centre_of_mass(self, q: ca.SX) -> ca.SX:
        pos, rot = fn.kinematics_function(self.art)(q)
        total, mass = ca.SX.zeros(3), 0.0
        for k, b in enumerate(self.model.bodies):
            R = ca.reshape(rot[:, k], 3, 3).T
            total += b.mass * (pos[:, k] + R @ ca.DM(b.com))
            mass += b.mass
        return total / mass

    def qdot(self, q: ca.SX, v: ca.SX) -> ca.SX:
        return fn.configuration_rate_function(self.art)(q, v)

    def external_forces(self, q: ca.SX, v: ca.SX, params: Mapping[str, ca.SX]) -> ca.SX:
        f = ca.SX.zeros(6, len(self.model.bodies))
        for term in self.forces:
            for body, wrench in term.wrenches(self, q, v, params):
                f[:, self.body_index[body]] += wrench
        return f

    def accelerations(self, q: ca.SX, v: ca.SX, u: ca.SX, tau: ca.SX, params: Mapping[str, ca.SX]) -> ca.SX:
        """a under actuator controls u (geared and clipped), extra generalized forces tau and the force terms."""
        applied = ca.vertcat(*actuator_forces(self.art, entries(u))) if self.model.nu else ca.SX.zeros(self.model.nv)
        return fn.forward_dynamics_function(self.art, True)(q, v, applied + tau, self.external_forces(q, v, params))


def _wrench(p: ca.SX, force: ca.SX, moment: ca.SX | None = None) -> ca.SX:
    """Spatial force of `force` at world point p (plus a pure moment), about the world origin."""
    return ca.vertcat(ca.cross(p, force) + (0 if moment is None else moment), force)


class ForceTerm:
    parameters: list[Parameter] = []

    def wrenches(self, plant: Plant, q: ca.SX, v: ca.SX, params: Mapping[str, ca.SX]) -> list[tuple[str, ca.SX]]:
        raise NotImplementedError


@dataclass
class ResistiveDrag(ForceTerm):
    """Linear anisotropic drag of straight segments (body, start, end in the body frame)."""

    segments: Sequence[tuple[str, tuple[float, float, float], tuple[float, float, float]]]
    tangential: float = 0.5
    normal: float = 5.0
    name: str = "fluid"

    def __post_init__(self) -> None:
        self.parameters = [
            Parameter(f"{self.name}.tangential_drag", 1, (self.tangential,), 0.0, 1e4, "N s/m^2",
                      "drag per unit length and unit speed along a segment"),
            Parameter(f"{self.name}.normal_drag", 1, (self.normal,), 0.0, 1e4, "N s/m^2",
                      "drag per unit length and unit speed across a segment")]

    def wrenches(self, plant, q, v, params):  # noqa: ANN001, ANN201
        ct, cn = params[f"{self.name}.tangential_drag"], params[f"{self.name}.normal_drag"]
        out = []
        for body, start, end in self.segments:
            a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
            length = float(np.linalg.norm(b - a))
            centre, velocity = plant.point(q, v, (body, tuple((a + b) / 2)))
            R, omega = plant.frame(q, v, body)
            axis = R @ ca.DM((b - a) / length)
            along = ca.dot(velocity, axis) * axis
            force = -length * (ct * along + cn * (velocity - along))
            moment = -cn * length**3 / 12 * (omega - ca.dot(omega, axis) * axis)
            out.append((body, _wrench(centre, force, moment)))
        return out


@dataclass
class PointSpring(ForceTerm):
    """k (p_b - p_a) + c (v_b - v_a) on point a, the opposite on point b (rest length 0)."""

    a: Point
    b: Point
    stiffness: float = 2000.0
    damping: float = 60.0
    name: str = "spring"

    def __post_init__(self) -> None:
        self.parameters = [Parameter(f"{self.name}.stiffness", 1, (self.stiffness,), 0.0, 1e7, "N/m"),
                           Parameter(f"{self.name}.damping", 1, (self.damping,), 0.0, 1e5, "N s/m")]

    def wrenches(self, plant, q, v, params):  # noqa: ANN001, ANN201
        (pa, va), (pb, vb) = plant.point(q, v, self.a), plant.point(q, v, self.b)
        f = params[f"{self.name}.stiffness"] * (pb - pa) + params[f"{self.name}.damping"] * (vb - va)
        return [(self.a[0], _wrench(pa, f)), (self.b[0], _wrench(pb, -f))]


@dataclass
class Separation(ForceTerm):
    """Points closer than `radius` are pushed apart by stiffness * (radius - distance), along the line between them."""

    points: Sequence[Point]
    radius: float = 0.5
    stiffness: float = 200.0
    name: str = "separation"

    def __post_init__(self) -> None:
        self.parameters = [Parameter(f"{self.name}.radius", 1, (self.radius,), 0.0, 100.0, "m"),
                           Parameter(f"{self.name}.stiffness", 1, (self.stiffness,), 0.0, 1e7, "N/m")]

    def wrenches(self, plant, q, v, params):  # noqa: ANN001, ANN201
        positions = [plant.point(q, v, p)[0] for p in self.points]
        radius, k = params[f"{self.name}.radius"], params[f"{self.name}.stiffness"]
        out = []
        for i in range(len(positions)):
            for j in range(i + 1, len(positions)):
                d = positions[i] - positions[j]
                distance = ca.sqrt(ca.sumsqr(d) + 1e-12)
                f = k * ca.fmax(0.0, radius - distance) * d / distance
                out += [(self.points[i][0], _wrench(positions[i], f)), (self.points[j][0], _wrench(positions[j], -f))]
        return out

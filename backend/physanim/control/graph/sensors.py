"""What a control graph can sense, as CasADi SX expressions of the state (q, v) of a model.

Coordinates and their rates; per contact point its world position, velocity, ground force and
contact (inside the ground, where the spring-damper pushes); per body its frame origin, velocity,
world pitch and pitch rate (planar figures: the rotation about z); the centre of mass and its
velocity; time since the start (t) and in the active state (time). Everything is an expression of
the symbols, so the whole graph inlines into one function with the dynamics.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca

from physanim.control.graph.expressions import Node
from physanim.dynamics import functions as fn
from physanim.dynamics.articulation import articulation
from physanim.models.schema import GroundContact, Model


class Sensors:
    """Sensor expressions of one state, built on demand and shared by every law and condition."""

    def __init__(self, model: Model, ground: GroundContact | None, q: ca.SX, v: ca.SX, t: ca.SX, time: ca.SX,
                 parameters: dict[str, ca.SX]):
        self.model, self.q, self.v = model, q, v
        art = articulation(model)
        self.qdot = fn.configuration_rate_function(art)(q, v)
        self.coordinates = model.coordinate_names()
        self.velocities = model.velocity_names()
        self.bodies = [b.name for b in model.bodies]
        self.points = [c.name for c in art.contacts]
        pos, rot = fn.kinematics_function(art)(q)
        self.body_position, self.body_rotation = pos, rot
        self.point_position, self.point_velocity = fn.contact_function(art)(q, v)
        self.point_force = fn.ground_force_function(art, ground)(q, v) if ground is not None and self.points \
            else ca.SX.zeros(3, len(self.points))
        mass = sum(b.mass for b in model.bodies if not b.massless)
        com = ca.SX.zeros(3, 1)
        for k, b in enumerate(model.bodies):
            if not b.massless and b.mass > 0:
                R = ca.reshape(rot[:, k], 3, 3).T  # row-major in the column
                com += b.mass * (pos[:, k] + ca.mtimes(R, ca.DM(list(b.com))))
        self.com = com / mass
        self.com_velocity = self.rate_of(self.com)
        self.values: dict[str, ca.SX] = {"t": t, "time": time, "pi": ca.SX(math.pi), "com_x": self.com[0],
                                         "com_y": self.com[1], "com_vx": self.com_velocity[0],
                                         "com_vy": self.com_velocity[1], **parameters}

    def rate_of(self, e: ca.SX) -> ca.SX:
        """d e / dt along the motion: (d e / d q) q'."""
        return ca.mtimes(ca.jacobian(e, self.q), self.qdot)

    def pitch(self, body: str) -> ca.SX:
        r = self.body_rotation[:, self.bodies.index(body)]
        return ca.atan2(r[3], r[0])  # R[1][0], R[0][0]: the body's x axis turned about z

    def joint_origin(self, body: str) -> ca.SX:
        return self.body_position[:, self.bodies.index(body)]

    def sensor(self, function: str, name: str) -> ca.SX:
        if function == "angle":
            return self.q[self.coordinates.index(name)]
        if function == "rate":
            return self.v[self.velocities.index(name)]
        if function in ("contact", "force", "px", "height", "pvx"):
            k = self.points.index(name)
            return {"contact": self.point_position[1, k] < 0, "force": self.point_force[1, k],
                    "px": self.point_position[0, k], "height": self.point_position[1, k],
                    "pvx": self.point_velocity[0, k]}[function]
        k = self.bodies.index(name)
        if function in ("x", "y"):
            return self.body_position["xy".index(function), k]
        if function in ("vx", "vy"):
            return self.rate_of(self.body_position["xy".index(function[1]), k])
        if function == "pitch":
            return self.pitch(name)
        if function == "pitch_rate":
            return self.rate_of(self.pitch(name))
        raise KeyError(function)

    def evaluate(self, node: Node) -> ca.SX:
        """The expression's value (truth values as 1 and 0)."""
        a = [self.evaluate(x) for x in node.args if x.op != "ref"]
        op, value = node.op, node.value
        if op in ("number", "bool"):
            return ca.SX(float(value))
        if op == "name":
            return self.values[str(value)]
        if op == "neg":
            return -a[0]
        if op == "pow":
            return a[0] ** a[1]
        if op == "arith":
            return _ARITH[str(value)](a[0], a[1])
        if op == "compare":
            return _COMPARE[str(value)](a[0], a[1])
        if op == "and":
            return ca.logic_and(a[0], a[1])
        if op == "or":
            return ca.logic_or(a[0], a[1])
        if op == "not":
            return ca.logic_not(a[0])
        if node.args and node.args[0].op == "ref":
            return self.sensor(str(value), str(node.args[0].value))
        return _MATH[str(value)](*a)


_ARITH: dict[str, Callable[[ca.SX, ca.SX], ca.SX]] = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": lambda a, b: a / b}
_COMPARE: dict[str, Callable[[ca.SX, ca.SX], ca.SX]] = {
    "<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
    "==": lambda a, b: a == b, "!=": lambda a, b: a != b}
_MATH: dict[str, Callable[..., ca.SX]] = {
    "abs": ca.fabs, "sqrt": ca.sqrt, "exp": ca.exp, "sin": ca.sin, "cos": ca.cos, "tan": ca.tan, "asin": ca.asin,
    "acos": ca.acos, "atan": ca.atan, "sign": ca.sign, "atan2": ca.atan2, "min": ca.fmin, "max": ca.fmax,
    "clip": lambda x, lo, hi: ca.fmin(ca.fmax(x, lo), hi), "if": ca.if_else}

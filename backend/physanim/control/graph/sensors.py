"""What a control graph can sense, as CasADi SX expressions of the state (q, v) of a model.

Coordinates and their rates; per contact point its world position, velocity, ground force and
contact (inside the ground, where the spring-damper pushes); per body its frame origin, velocity,
world pitch and pitch rate (planar figures: the rotation about z); the centre of mass and its
velocity; time since the start (t) and in the active state (time). Everything is an expression of
the symbols, so the whole graph inlines into one function with the dynamics.

3D models (y up): a body's rotation is read as yaw, pitch, roll with R = Ry(yaw) Rz(pitch) Rx(roll) (yaw
about the world's vertical, then pitch about the turned z, then roll about the body's own x; pitch in
[-pi/2, pi/2]). The *heading* is the yaw of the root body (the pelvis): the heading frame H = Ry(heading)
faces along the root's x axis projected on the floor. Every horizontal reading of a 3D model is in the heading
frame: x forward, z to the right (H^T of the world vector, positions through the world origin; velocities are
world velocities expressed in H, not rates of the rotated coordinates); y is height, as in the world. Planar
models read exactly as before (the world frame; pitch = the rotation about z, in (-pi, pi]).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca

from physanim.control.graph.expressions import Node
from physanim.simulation import ArticulatedPlant


class Sensors:
    """Sensor expressions of one state, built on demand and shared by every law and condition."""

    def __init__(self, plant: ArticulatedPlant, q: ca.SX, v: ca.SX, t: ca.SX, time: ca.SX,
                 parameters: dict[str, ca.SX]):
        figure = plant.figure
        self.model, self.q, self.v = figure.model, q, v
        self.qdot = plant.qdot(q, v)
        self.coordinates, self.velocities = list(figure.coordinates), list(figure.velocities)
        self.bodies, self.points = list(figure.bodies), list(figure.contacts)
        self.body_position, self.body_rotation = figure.kinematics_function()(q)
        self.point_position, self.point_velocity = figure.contact_function()(q, v)
        self.point_force = plant.contact_forces(q, v) if plant.contacts else ca.SX.zeros(3, len(self.points))
        self.com, self.com_velocity = figure.com_function()(q, v)
        self.spatial = not figure.planar
        self._spin: dict[str, ca.SX] = {}
        self.heading = self.yaw(self.bodies[0]) if self.spatial else ca.SX(0.0)
        com, com_velocity = self.horizontal(self.com), self.horizontal(self.com_velocity)
        self.values: dict[str, ca.SX] = {"t": t, "time": time, "pi": ca.SX(math.pi), "com_x": com[0],
                                         "com_y": com[1], "com_vx": com_velocity[0],
                                         "com_vy": com_velocity[1], **parameters}
        if self.spatial:
            self.values |= {"com_z": com[2], "com_vz": com_velocity[2], "facing": self.heading,
                            "facing_rate": self.rate_of(self.heading)}

    def horizontal(self, w: ca.SX) -> ca.SX:
        """A world vector in the heading frame (3D models; planar ones: as it is): H^T w, H = Ry(heading)."""
        if not self.spatial:
            return w
        c, s = ca.cos(self.heading), ca.sin(self.heading)
        return ca.vertcat(c * w[0] - s * w[2], w[1], s * w[0] + c * w[2])

    def rotation(self, body: str) -> ca.SX:
        """The body's rotation in the world (3 x 3, its axes as columns)."""
        return ca.reshape(self.body_rotation[:, self.bodies.index(body)], 3, 3).T  # stored row-major

    def angular_velocity(self, body: str) -> ca.SX:
        """The body's angular velocity in the world, down the tree from the root: the parent's plus the joint's
        own (free and ball joints: v in the body's frame; hinges: the axis times the rate; slides, welds: none)."""
        if body not in self._spin:
            b = self.model.bodies[self.bodies.index(body)]
            parent = self.angular_velocity(b.parent) if b.parent is not None else ca.SX.zeros(3, 1)
            R, kind = self.rotation(body), b.joint.type
            if kind in ("free", "ball"):
                i = self.velocities.index(f"{b.joint_name}_wx")
                own = ca.mtimes(R, self.v[i:i + 3])
            elif kind == "revolute":
                own = ca.mtimes(R, ca.DM(b.joint.axis)) * self.v[self.velocities.index(b.joint_name)]
            elif kind in ("prismatic", "fixed"):
                own = ca.SX.zeros(3, 1)
            else:  # a planar joint: vee(R' R^T) along the motion
                W = ca.mtimes(ca.reshape(self.rate_of(ca.vec(R)), 3, 3), R.T)
                return ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
            self._spin[body] = parent + own
        return self._spin[body]

    def yaw(self, body: str) -> ca.SX:
        r = self.body_rotation[:, self.bodies.index(body)]
        return ca.atan2(-r[6], r[0])  # -R[2][0], R[0][0]: the body's x axis turned about y

    def roll(self, body: str) -> ca.SX:
        r = self.body_rotation[:, self.bodies.index(body)]
        return ca.atan2(-r[5], r[4])  # -R[1][2], R[1][1]

    def rate_of(self, e: ca.SX) -> ca.SX:
        """d e / dt along the motion: (d e / d q) q'."""
        return ca.mtimes(ca.jacobian(e, self.q), self.qdot)

    def pitch(self, body: str) -> ca.SX:
        r = self.body_rotation[:, self.bodies.index(body)]
        if self.spatial:  # the elevation of the body's x axis: R[1][0] = sin(pitch)
            return ca.atan2(r[3], ca.sqrt(r[0] ** 2 + r[6] ** 2))
        return ca.atan2(r[3], r[0])  # R[1][0], R[0][0]: the body's x axis turned about z

    def joint_origin(self, body: str) -> ca.SX:
        return self.body_position[:, self.bodies.index(body)]

    def sensor(self, function: str, name: str) -> ca.SX:
        if function == "angle":
            return self.q[self.coordinates.index(name)]
        if function == "rate":
            return self.v[self.velocities.index(name)]
        if function in ("contact", "force", "px", "height", "pvx", "pz", "pvz"):
            k = self.points.index(name)
            if function == "contact":
                return self.point_position[1, k] < 0
            if function == "force":
                return self.point_force[1, k]
            if function == "height":
                return self.point_position[1, k]
            if function in ("px", "pz"):
                return self.horizontal(self.point_position[:, k])["xyz".index(function[1])]
            return self.horizontal(self.point_velocity[:, k])["xyz".index(function[2])]
        k = self.bodies.index(name)
        if not self.spatial and function in ("x", "y", "vx", "vy"):  # planar: the world frame, as always
            if function in ("x", "y"):
                return self.body_position["xy".index(function), k]
            return self.rate_of(self.body_position["xy".index(function[1]), k])
        if function in ("x", "y", "z"):
            return self.horizontal(self.body_position[:, k])["xyz".index(function)]
        if function in ("vx", "vy", "vz"):
            return self.horizontal(self.rate_of(self.body_position[:, k]))["xyz".index(function[1])]
        angle = {"pitch": self.pitch, "roll": self.roll, "yaw": self.yaw}
        if function in angle:
            return angle[function](name)
        if function.endswith("_rate") and function[:-5] in angle:
            return self.rate_of(angle[function[:-5]](name))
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

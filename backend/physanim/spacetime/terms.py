"""What a spacetime problem needs of a model, as named casadi Functions built once per model.

All come from the articulated dynamics (dynamics/functions.py): inverse dynamics for the
equations of motion, the kinematics for body points and the centre of mass, the contact
points with their velocities, and the time derivative of those velocities (J a + J' v), which
keeps a stance foot at rest in a collocation scheme. Called with SX arguments, each Function
inlines into the transcription's expressions.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from physanim.dynamics import functions as fn
from physanim.dynamics.articulation import Articulation, articulation, model_key
from physanim.models.schema import Model


class ModelTerms:
    """The model's dynamics and kinematics for a transcription (one instance per model content)."""

    def __init__(self, model: Model):
        art = articulation(model)
        self.model: Model = model
        self.art: Articulation = art
        self.nq, self.nv, self.nu = model.nq, model.nv, model.nu
        self.coordinates = model.coordinate_names()
        self.velocities = model.velocity_names()
        self.actuators = [a.name for a in model.actuators]
        self.contacts = [c.name for c in art.contacts]
        self.contact_body = {c.name: c.body for c in art.contacts}
        self.bodies = [b.name for b in model.bodies]
        self.gravity = np.asarray(model.gravity, dtype=float)
        self.total_mass = float(sum(b.mass for b in model.bodies))
        # generalized force of each actuator: tau = B u (the gear at its DOF)
        self.B = np.zeros((model.nv, model.nu))
        for k, drive in enumerate(art.drives):
            self.B[drive.v_index, k] = drive.gear
        self.inverse_dynamics = fn.inverse_dynamics_function(art)  # (q, v, a, f_ext) -> tau, passive forces included
        self.contact = fn.contact_function(art)  # (q, v) -> (position, velocity) 3 x n_contacts
        self.contact_acceleration = _contact_acceleration(art)  # (q, v, a) -> 3 x n_contacts
        self.com = _com(art, model)  # (q, v) -> (position, velocity)
        self._points: dict[tuple, ca.Function] = {}

    def contact_wrench(self, q: ca.SX, forces: dict[str, ca.SX]) -> ca.SX:
        """External forces (6 x n_bodies: [moment about the origin; force], world) of contact forces at points."""
        position = self.contact(q, ca.SX.zeros(self.nv))[0]
        columns = {b: ca.SX.zeros(6, 1) for b in self.bodies}
        for name, force in forces.items():
            p = position[:, self.contacts.index(name)]
            columns[self.contact_body[name]] += ca.vertcat(ca.cross(p, force), force)
        return ca.horzcat(*columns.values())

    def point(self, body: str, offset: tuple[float, float, float]) -> ca.Function:
        """(q, v) -> (position, velocity) in the world of a point fixed in `body` (offset in its frame, m)."""
        key = (body, tuple(float(x) for x in offset))
        if key not in self._points:
            self._points[key] = _point(self.art, self.bodies.index(body), key[1])
        return self._points[key]

    def actuator_velocity(self, v: ca.SX) -> ca.SX:
        """Velocity at each actuator's DOF, times its gear (so that power = u * this)."""
        return ca.mtimes(self.B.T, v)


@lru_cache(maxsize=32)
def model_terms_cached(key: str, model_json: str) -> ModelTerms:
    return ModelTerms(Model.model_validate_json(model_json))


def model_terms(model: Model) -> ModelTerms:
    """The terms of a model, built once per model content in this process."""
    return model_terms_cached(model_key(model), model.model_dump_json())


def _rotation(rot: ca.SX, k: int) -> ca.SX:
    """3x3 rotation of body k from the kinematics' row-major 9 x n_bodies output."""
    return ca.reshape(rot[:, k], 3, 3).T


def _contact_acceleration(art: Articulation) -> ca.Function:
    q, v, a = ca.SX.sym("q", art.nq), ca.SX.sym("v", art.nv), ca.SX.sym("a", art.nv)
    velocity = ca.vec(fn.contact_function(art)(q, v)[1])
    accel = ca.jtimes(velocity, q, v) + ca.jtimes(velocity, v, a)
    n = len(art.contacts)
    return ca.Function("contact_acceleration", [q, v, a], [ca.reshape(accel, 3, n)], ["q", "v", "a"], ["acceleration"],
                       {"cse": True})


def _com(art: Articulation, model: Model) -> ca.Function:
    q, v = ca.SX.sym("q", art.nq), ca.SX.sym("v", art.nv)
    pos, rot = fn.kinematics_function(art)(q)
    total = ca.SX.zeros(3)
    for k, b in enumerate(model.bodies):
        total += b.mass * (pos[:, k] + ca.mtimes(_rotation(rot, k), ca.DM(b.com)))
    com = total / sum(b.mass for b in model.bodies)
    return ca.Function("centre_of_mass", [q, v], [com, ca.jtimes(com, q, v)], ["q", "v"], ["position", "velocity"],
                       {"cse": True})


def _point(art: Articulation, body: int, offset: tuple[float, float, float]) -> ca.Function:
    q, v = ca.SX.sym("q", art.nq), ca.SX.sym("v", art.nv)
    pos, rot = fn.kinematics_function(art)(q)
    p = pos[:, body] + ca.mtimes(_rotation(rot, body), ca.DM(offset))
    return ca.Function("body_point", [q, v], [p, ca.jtimes(p, q, v)], ["q", "v"], ["position", "velocity"],
                       {"cse": True})

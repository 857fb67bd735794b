"""What a transcription writes with a figure beyond its named functions: contact forces as the external
forces of the equations of motion, and the velocity at each actuator (for power objectives).

Everything else a spacetime problem needs of a model comes from its Figure (dynamics/figure.py):
inverse dynamics for the equations of motion, kinematics for body points and the centre of mass,
the contact points with their velocities and accelerations (J a + J' v, which keeps a stance foot
at rest). Called with SX arguments, each Function inlines into the transcription's expressions.
"""

from __future__ import annotations

import casadi as ca

from physanim.dynamics.figure import Figure


def contact_wrench(figure: Figure, q: ca.SX, forces: dict[str, ca.SX]) -> ca.SX:
    """External forces (6 x n_bodies: [moment about the origin; force], world) of contact forces at points."""
    position = figure.contact_function()(q, ca.SX.zeros(figure.nv))[0]
    columns = {b: ca.SX.zeros(6, 1) for b in figure.bodies}
    for name, force in forces.items():
        p = position[:, figure.contacts.index(name)]
        columns[figure.contact_body[name]] += ca.vertcat(ca.cross(p, force), force)
    return ca.horzcat(*columns.values())


def contact_inverse_dynamics(figure: Figure) -> ca.Function:
    """(q, v, a, f) -> the generalized forces the motion needs with ground forces f on every contact point
    (stacked, 3 a point, world) helping: what is left for the actuators and, unactuated, unexplained."""
    q, v, a = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv), ca.SX.sym("a", figure.nv)
    f = ca.SX.sym("f", 3 * len(figure.contacts))
    forces = {c: f[3 * k: 3 * k + 3] for k, c in enumerate(figure.contacts)}
    wrench = contact_wrench(figure, q, forces) if forces else ca.SX.zeros(6, len(figure.bodies))
    return ca.Function("contact_inverse_dynamics", [q, v, a, f], [figure.inverse_dynamics_function()(q, v, a, wrench)])


def actuator_velocity(figure: Figure, v: ca.SX) -> ca.SX:
    """Velocity at each actuator's DOF, times its gear (so that power = u * this)."""
    return ca.mtimes(figure.actuation.T, v)

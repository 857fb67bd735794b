"""The algorithms as named casadi.Functions (SX inside, so cheap to evaluate), built from a Figure.

A Function evaluates numbers (DM/numpy), inlines into SX expressions, and appears as a call
node in MX graphs: the one code path for simulation, the API and spacetime optimization.
External forces come in as a 6 x n_bodies matrix, one column per body of the model (in the
model's order): [moment about the world origin; force], world frame (N m, N).

Call them through the figure (`figure.inverse_dynamics_function()`), which builds each once per
figure and keeps it in the process cache; a builder calls its siblings the same way.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import casadi as ca

from physanim.dynamics.aba import aba
from physanim.dynamics.articulation import Articulation, body_alone
from physanim.dynamics.crba import crba
from physanim.dynamics.energy import kinetic_energy, potential_energy
from physanim.dynamics.forces import ground_forces, passive_forces, world_to_link_forces
from physanim.dynamics.joints import configuration_rate, entries, normalize_quaternions
from physanim.dynamics.kinematics import body_poses, contact_points
from physanim.dynamics.linalg import spd_solve
from physanim.dynamics.rnea import rnea
from physanim.dynamics.spatial import Force, Scalar, add, mul, sub, total
from physanim.models.schema import GroundContact

if TYPE_CHECKING:
    from physanim.dynamics.figure import Figure

_OPTIONS = {"cse": True}  # common subexpressions (e.g. the kinematics shared by contact and ABA) once


def _col(xs: list[Scalar]) -> ca.SX:
    return ca.vertcat(*[ca.SX(x) if isinstance(x, (int, float)) else x for x in xs]) if xs else ca.SX(0, 1)


def _symbols(art: Articulation) -> tuple[ca.SX, ca.SX, list[Scalar], list[Scalar]]:
    q, v = ca.SX.sym("q", art.nq), ca.SX.sym("v", art.nv)
    return q, v, entries(q), entries(v)


def _external(art: Articulation, qs: list[Scalar]) -> tuple[ca.SX, list[Force | None]]:
    f = ca.SX.sym("f_ext", 6, len(art.bodies))
    per_body = {name: (tuple(f[0:3, k][i] for i in range(3)), tuple(f[3:6, k][i] for i in range(3)))
                for k, name in enumerate(art.bodies)}
    return f, world_to_link_forces(art, qs, per_body)


def _less_passive(tau: list[Scalar], art: Articulation, qs: list[Scalar], vs: list[Scalar], on: bool) -> list[Scalar]:
    """tau minus the passive joint forces (so that they count as part of the dynamics), or tau as is."""
    return [sub(t, p) for t, p in zip(tau, passive_forces(art, qs, vs), strict=True)] if on else tau


def _plus_passive(tau: list[Scalar], art: Articulation, qs: list[Scalar], vs: list[Scalar], on: bool) -> list[Scalar]:
    return [add(t, p) for t, p in zip(tau, passive_forces(art, qs, vs), strict=True)] if on else tau


def inverse_dynamics_function(figure: Figure, passive: bool = True) -> ca.Function:
    """(q, v, a, f_ext) -> tau: the applied generalized forces that produce accelerations a."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    a = ca.SX.sym("a", art.nv)
    f, f_link = _external(art, qs)
    tau = _less_passive(rnea(art, qs, vs, entries(a), f_link), art, qs, vs, passive)
    return ca.Function("inverse_dynamics", [q, v, a, f], [_col(tau)], ["q", "v", "a", "f_ext"], ["tau"], _OPTIONS)


def body_inverse_dynamics_function(figure: Figure, body: str) -> ca.Function:
    """(q, v, a) -> the generalized forces that `body`'s own inertia takes, gravity included (its share of
    inverse dynamics: see articulation.body_alone)."""
    art = body_alone(figure.articulation, figure.model, body)
    q, v, qs, vs = _symbols(art)
    a = ca.SX.sym("a", art.nv)
    tau = rnea(art, qs, vs, entries(a))
    return ca.Function("body_inverse_dynamics", [q, v, a], [_col(tau)], ["q", "v", "a"], ["tau"], _OPTIONS)


def forward_dynamics_function(figure: Figure, passive: bool = True) -> ca.Function:
    """(q, v, tau, f_ext) -> a by the articulated-body algorithm."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    tau = ca.SX.sym("tau", art.nv)
    f, f_link = _external(art, qs)
    a = aba(art, qs, vs, _plus_passive(entries(tau), art, qs, vs, passive), f_link)
    return ca.Function("forward_dynamics", [q, v, tau, f], [_col(a)], ["q", "v", "tau", "f_ext"], ["a"], _OPTIONS)


def mass_matrix_function(figure: Figure) -> ca.Function:
    """q -> M(q) by the composite-rigid-body algorithm."""
    art = figure.articulation
    q, _, qs, _ = _symbols(art)
    M = crba(art, qs)
    return ca.Function("mass_matrix", [q], [ca.vertcat(*[ca.horzcat(*[ca.SX(x) for x in row]) for row in M])],
                       ["q"], ["M"], _OPTIONS)


def hybrid_dynamics_function(figure: Figure, motion_mask: tuple[bool, ...], passive: bool = True) -> ca.Function:
    """(q, v, tau_given, a_given, f_ext) -> (a, tau) where DOF k has its motion given iff motion_mask[k].

    With h = RNEA(q, v, a with zeros at the force-given DOFs f) the equations of motion split into
    M_ff a_f = tau_f - h_f and tau_m = h_m + M_mf a_f (m: motion-given DOFs); M_ff is positive
    definite, solved by L^T D L. Entries of tau_given at motion DOFs and of a_given at force DOFs
    are ignored.
    """
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    tau_given, a_given = ca.SX.sym("tau_given", art.nv), ca.SX.sym("a_given", art.nv)
    f, f_link = _external(art, qs)
    given_a = entries(a_given)
    a_mixed = [given_a[k] if motion_mask[k] else 0.0 for k in range(art.nv)]
    h = _less_passive(rnea(art, qs, vs, a_mixed, f_link), art, qs, vs, passive)
    force_dofs = [k for k in range(art.nv) if not motion_mask[k]]
    motion_dofs = [k for k in range(art.nv) if motion_mask[k]]
    a_out, tau_out = list(a_mixed), list(h)
    if force_dofs:
        M = crba(art, qs)
        given_tau = entries(tau_given)
        M_ff = [[M[i][j] for j in force_dofs] for i in force_dofs]
        a_f = spd_solve(M_ff, [sub(given_tau[k], h[k]) for k in force_dofs])
        for k, ak in zip(force_dofs, a_f, strict=True):
            a_out[k], tau_out[k] = ak, given_tau[k]
        for m in motion_dofs:
            tau_out[m] = add(h[m], total([mul(M[m][k], ak) for k, ak in zip(force_dofs, a_f, strict=True)]))
    return ca.Function("hybrid_dynamics", [q, v, tau_given, a_given, f], [_col(a_out), _col(tau_out)],
                       ["q", "v", "tau_given", "a_given", "f_ext"], ["a", "tau"], _OPTIONS)


def forward_dynamics_crba_function(figure: Figure, passive: bool = True) -> ca.Function:
    """(q, v, tau, f_ext) -> a = M^-1 (tau - h): a second route to forward dynamics, to cross-check the ABA."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    tau = ca.SX.sym("tau", art.nv)
    f, f_link = _external(art, qs)
    h = _less_passive(rnea(art, qs, vs, [0.0] * art.nv, f_link), art, qs, vs, passive)
    a = spd_solve(crba(art, qs), [sub(t, hk) for t, hk in zip(entries(tau), h, strict=True)])
    return ca.Function("forward_dynamics_crba", [q, v, tau, f], [_col(a)], ["q", "v", "tau", "f_ext"], ["a"], _OPTIONS)


def kinematics_function(figure: Figure) -> ca.Function:
    """q -> (positions 3 x n_bodies, rotations 9 x n_bodies, row-major, body axes as columns) in the world."""
    art = figure.articulation
    q, _, qs, _ = _symbols(art)
    poses = body_poses(art, qs)
    pos = ca.horzcat(*[_col(list(p)) for p, _ in poses.values()])
    rot = ca.horzcat(*[_col([x for row in R for x in row]) for _, R in poses.values()])
    return ca.Function("kinematics", [q], [pos, rot], ["q"], ["position", "rotation"], _OPTIONS)


def contact_function(figure: Figure) -> ca.Function:
    """(q, v) -> (positions, velocities) of the contact points, 3 x n_contacts each, world frame."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    pts = contact_points(art, qs, vs)
    pos = ca.horzcat(*[_col(list(p)) for p, _ in pts]) if pts else ca.SX(3, 0)
    vel = ca.horzcat(*[_col(list(pv)) for _, pv in pts]) if pts else ca.SX(3, 0)
    return ca.Function("contact_points", [q, v], [pos, vel], ["q", "v"], ["position", "velocity"], _OPTIONS)


def energy_function(figure: Figure) -> ca.Function:
    """(q, v) -> (kinetic, potential) energy (J)."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    return ca.Function("energy", [q, v], [_col([kinetic_energy(art, qs, vs)]), _col([potential_energy(art, qs)])],
                       ["q", "v"], ["kinetic", "potential"], _OPTIONS)


def configuration_rate_function(figure: Figure) -> ca.Function:
    """(q, v) -> dq/dt."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    return ca.Function("configuration_rate", [q, v], [_col(configuration_rate(art.links, art.nq, qs, vs))],
                       ["q", "v"], ["qdot"], _OPTIONS)


def normalize_function(figure: Figure) -> ca.Function:
    """q -> q with unit quaternions."""
    art = figure.articulation
    q, _, qs, _ = _symbols(art)
    return ca.Function("normalize", [q], [_col(normalize_quaternions(art.links, qs))], ["q"], ["q_unit"], _OPTIONS)


def ground_force_function(figure: Figure, ground: GroundContact) -> ca.Function:
    """(q, v) -> ground force on each contact point, 3 x n_contacts (world frame, N)."""
    art = figure.articulation
    q, v, qs, vs = _symbols(art)
    forces = ground_forces(ground, contact_points(art, qs, vs))
    F = ca.horzcat(*[_col(list(f)) for f in forces]) if forces else ca.SX(3, 0)
    return ca.Function("ground_force", [q, v], [F], ["q", "v"], ["contact_force"], _OPTIONS)


def contact_jacobian_function(figure: Figure) -> ca.Function:
    """q -> (contact positions 3 x n_c, the Jacobian of their stacked velocities with respect to v)."""
    q, v = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv)
    position, velocity = figure.contact_function()(q, v)
    return ca.Function("contact_jacobian", [q], [position, ca.jacobian(ca.vec(velocity), v)], ["q"], ["p", "J"])


def contact_acceleration_function(figure: Figure) -> ca.Function:
    """(q, v, a) -> J a + J' v of each contact point, 3 x n_c: zero keeps a stance point at rest."""
    q, v, a = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv), ca.SX.sym("a", figure.nv)
    velocity = ca.vec(figure.contact_function()(q, v)[1])
    qdot = v if figure.nq == figure.nv else figure.configuration_rate_function()(q, v)  # ball, free: q' = G(q) v
    accel = ca.jtimes(velocity, q, qdot) + ca.jtimes(velocity, v, a)
    return ca.Function("contact_acceleration", [q, v, a], [ca.reshape(accel, 3, len(figure.contacts))],
                       ["q", "v", "a"], ["acceleration"], _OPTIONS)


def _rotation(rot: ca.SX, k: int) -> ca.SX:
    """3x3 rotation of body k from the kinematics' row-major 9 x n_bodies output."""
    return ca.reshape(rot[:, k], 3, 3).T


def com_function(figure: Figure) -> ca.Function:
    """(q, v) -> (position, velocity) of the centre of mass, world frame."""
    q, v = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv)
    pos, rot = figure.kinematics_function()(q)
    total_ = ca.SX.zeros(3)
    for k, b in enumerate(figure.model.bodies):
        if b.mass > 0:
            total_ += b.mass * (pos[:, k] + ca.mtimes(_rotation(rot, k), ca.DM(list(b.com))))
    com = total_ / figure.total_mass
    qdot = figure.configuration_rate_function()(q, v)
    return ca.Function("centre_of_mass", [q, v], [com, ca.jtimes(com, q, qdot)], ["q", "v"], ["position", "velocity"],
                       _OPTIONS)


def point_function(figure: Figure, body: str, offset: tuple[float, float, float]) -> ca.Function:
    """(q, v) -> (position, velocity) in the world of a point fixed in `body` (offset in its frame, m)."""
    q, v = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv)
    k = figure.bodies.index(body)
    pos, rot = figure.kinematics_function()(q)
    p = pos[:, k] + ca.mtimes(_rotation(rot, k), ca.DM(list(offset)))
    qdot = figure.configuration_rate_function()(q, v)
    return ca.Function("body_point", [q, v], [p, ca.jtimes(p, q, qdot)], ["q", "v"], ["position", "velocity"],
                       _OPTIONS)


def rates_to_velocities_function(figure: Figure) -> ca.Function:
    """(q, q', q'') -> (v, v'). q' = G(q) v is linear in v, so v = G^+ q' and v' = G^+ q'' + (dG^+/dq q') q'
    (for hinges, slides and planar coordinates v = q'; ball and free joints differ)."""
    nq, nv = figure.nq, figure.nv
    q, qd, qdd = ca.SX.sym("q", nq), ca.SX.sym("qd", nq), ca.SX.sym("qdd", nq)
    v = ca.SX.sym("v", nv)
    G = ca.jacobian(figure.configuration_rate_function()(q, v), v)
    velocity = ca.solve(ca.mtimes(G.T, G), ca.mtimes(G.T, qd))
    acceleration = ca.jtimes(velocity, q, qd) + ca.jtimes(velocity, qd, qdd)
    return ca.Function("rates_to_velocities", [q, qd, qdd], [velocity, acceleration], ["q", "qd", "qdd"], ["v", "a"])


def frame_function(figure: Figure, body: str) -> ca.Function:
    """(q, v) -> (R, omega): the rotation of `body` (3 x 3, its axes as columns, world) and its angular
    velocity in the world frame."""
    q, v = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv)
    R = _rotation(figure.kinematics_function()(q)[1], figure.bodies.index(body))
    Rdot = ca.reshape(ca.jtimes(ca.vec(R), q, figure.configuration_rate_function()(q, v)), 3, 3)
    W = ca.mtimes(Rdot, R.T)
    return ca.Function("body_frame", [q, v], [R, ca.vertcat(W[2, 1], W[0, 2], W[1, 0])], ["q", "v"],
                       ["rotation", "angular_velocity"], _OPTIONS)

"""The algorithms as named casadi.Functions, built once per model (SX inside, so cheap to evaluate).

A Function evaluates numbers (DM/numpy), inlines into SX expressions, and appears as a call
node in MX graphs: the one code path for simulation, the API and spacetime optimization.
External forces come in as a 6 x n_bodies matrix, one column per body of the model (in the
model's order): [moment about the world origin; force], world frame (N m, N).
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import casadi as ca
from pydantic import BaseModel

from physanim.dynamics.aba import aba
from physanim.dynamics.articulation import Articulation
from physanim.dynamics.crba import crba
from physanim.dynamics.energy import kinetic_energy, potential_energy
from physanim.dynamics.forces import actuator_forces, contact_link_forces, passive_forces, world_to_link_forces
from physanim.dynamics.integrators import INTEGRATORS, IntegratorName
from physanim.dynamics.joints import configuration_rate, entries, normalize_quaternions
from physanim.dynamics.kinematics import body_poses, contact_points
from physanim.dynamics.linalg import spd_solve
from physanim.dynamics.rnea import rnea
from physanim.dynamics.spatial import Force, Scalar, add, mul, sub, total
from physanim.models.schema import GroundContact

_OPTIONS = {"cse": True}  # common subexpressions (e.g. the kinematics shared by contact and ABA) once
_CACHE_SIZE = 256  # Functions kept per process; a server sees many inline models over its life
_cache: OrderedDict[tuple, ca.Function] = OrderedDict()


def _memo(build: Callable[..., ca.Function]) -> Callable[..., ca.Function]:
    """Build each Function once per (model content, options); least recently used ones are dropped."""

    def wrapper(art: Articulation, *args: Any, **kwargs: Any) -> ca.Function:
        key = (build.__name__, art.key, *map(_hashable, args), *((k, _hashable(a)) for k, a in sorted(kwargs.items())))
        if key in _cache:
            _cache.move_to_end(key)
        else:
            _cache[key] = build(art, *args, **kwargs)
            if len(_cache) > _CACHE_SIZE:
                _cache.popitem(last=False)
        return _cache[key]

    wrapper.__name__ = build.__name__
    wrapper.__doc__ = build.__doc__
    return wrapper


def _hashable(a: Any) -> Any:
    return a.model_dump_json() if isinstance(a, BaseModel) else a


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


@_memo
def inverse_dynamics_function(art: Articulation, passive: bool = True) -> ca.Function:
    """(q, v, a, f_ext) -> tau: the applied generalized forces that produce accelerations a."""
    q, v, qs, vs = _symbols(art)
    a = ca.SX.sym("a", art.nv)
    f, f_link = _external(art, qs)
    tau = _less_passive(rnea(art, qs, vs, entries(a), f_link), art, qs, vs, passive)
    return ca.Function("inverse_dynamics", [q, v, a, f], [_col(tau)], ["q", "v", "a", "f_ext"], ["tau"], _OPTIONS)


@_memo
def forward_dynamics_function(art: Articulation, passive: bool = True) -> ca.Function:
    """(q, v, tau, f_ext) -> a by the articulated-body algorithm."""
    q, v, qs, vs = _symbols(art)
    tau = ca.SX.sym("tau", art.nv)
    f, f_link = _external(art, qs)
    a = aba(art, qs, vs, _plus_passive(entries(tau), art, qs, vs, passive), f_link)
    return ca.Function("forward_dynamics", [q, v, tau, f], [_col(a)], ["q", "v", "tau", "f_ext"], ["a"], _OPTIONS)


@_memo
def mass_matrix_function(art: Articulation) -> ca.Function:
    """q -> M(q) by the composite-rigid-body algorithm."""
    q, _, qs, _ = _symbols(art)
    M = crba(art, qs)
    return ca.Function("mass_matrix", [q], [ca.vertcat(*[ca.horzcat(*[ca.SX(x) for x in row]) for row in M])],
                       ["q"], ["M"], _OPTIONS)


@_memo
def hybrid_dynamics_function(art: Articulation, motion_mask: tuple[bool, ...], passive: bool = True) -> ca.Function:
    """(q, v, tau_given, a_given, f_ext) -> (a, tau) where DOF k has its motion given iff motion_mask[k].

    With h = RNEA(q, v, a with zeros at the force-given DOFs f) the equations of motion split into
    M_ff a_f = tau_f - h_f and tau_m = h_m + M_mf a_f (m: motion-given DOFs); M_ff is positive
    definite, solved by L^T D L. Entries of tau_given at motion DOFs and of a_given at force DOFs
    are ignored.
    """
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


@_memo
def forward_dynamics_crba_function(art: Articulation, passive: bool = True) -> ca.Function:
    """(q, v, tau, f_ext) -> a = M^-1 (tau - h): a second route to forward dynamics, to cross-check the ABA."""
    q, v, qs, vs = _symbols(art)
    tau = ca.SX.sym("tau", art.nv)
    f, f_link = _external(art, qs)
    h = _less_passive(rnea(art, qs, vs, [0.0] * art.nv, f_link), art, qs, vs, passive)
    a = spd_solve(crba(art, qs), [sub(t, hk) for t, hk in zip(entries(tau), h, strict=True)])
    return ca.Function("forward_dynamics_crba", [q, v, tau, f], [_col(a)], ["q", "v", "tau", "f_ext"], ["a"], _OPTIONS)


@_memo
def kinematics_function(art: Articulation) -> ca.Function:
    """q -> (positions 3 x n_bodies, rotations 9 x n_bodies, row-major, body axes as columns) in the world."""
    q, _, qs, _ = _symbols(art)
    poses = body_poses(art, qs)
    pos = ca.horzcat(*[_col(list(p)) for p, _ in poses.values()])
    rot = ca.horzcat(*[_col([x for row in R for x in row]) for _, R in poses.values()])
    return ca.Function("kinematics", [q], [pos, rot], ["q"], ["position", "rotation"], _OPTIONS)


@_memo
def contact_function(art: Articulation) -> ca.Function:
    """(q, v) -> (positions, velocities) of the contact points, 3 x n_contacts each, world frame."""
    q, v, qs, vs = _symbols(art)
    pts = contact_points(art, qs, vs)
    pos = ca.horzcat(*[_col(list(p)) for p, _ in pts]) if pts else ca.SX(3, 0)
    vel = ca.horzcat(*[_col(list(pv)) for _, pv in pts]) if pts else ca.SX(3, 0)
    return ca.Function("contact_points", [q, v], [pos, vel], ["q", "v"], ["position", "velocity"], _OPTIONS)


@_memo
def energy_function(art: Articulation) -> ca.Function:
    """(q, v) -> (kinetic, potential) energy (J)."""
    q, v, qs, vs = _symbols(art)
    return ca.Function("energy", [q, v], [_col([kinetic_energy(art, qs, vs)]), _col([potential_energy(art, qs)])],
                       ["q", "v"], ["kinetic", "potential"], _OPTIONS)


@_memo
def accelerations_function(art: Articulation, ground: GroundContact | None) -> ca.Function:
    """(q, v, u) -> a under actuator controls u, passive joint forces and (unless ground is None) ground contact."""
    q, v, qs, vs = _symbols(art)
    u = ca.SX.sym("u", art.nu)
    tau = [add(d, p) for d, p in zip(actuator_forces(art, entries(u)), passive_forces(art, qs, vs), strict=True)]
    f_link = contact_link_forces(art, ground, qs, vs)[0] if ground is not None and art.contacts else None
    a = aba(art, qs, vs, tau, f_link)
    return ca.Function("accelerations", [q, v, u], [_col(a)], ["q", "v", "u"], ["a"], _OPTIONS)


@_memo
def configuration_rate_function(art: Articulation) -> ca.Function:
    """(q, v) -> dq/dt."""
    q, v, qs, vs = _symbols(art)
    return ca.Function("configuration_rate", [q, v], [_col(configuration_rate(art.links, art.nq, qs, vs))],
                       ["q", "v"], ["qdot"], _OPTIONS)


@_memo
def normalize_function(art: Articulation) -> ca.Function:
    """q -> q with unit quaternions."""
    q, _, qs, _ = _symbols(art)
    return ca.Function("normalize", [q], [_col(normalize_quaternions(art.links, qs))], ["q"], ["q_unit"], _OPTIONS)


@_memo
def step_function(art: Articulation, ground: GroundContact | None, dt: float, integrator: IntegratorName = "rk4",
                  ) -> ca.Function:
    """(x, u) -> (x_next, contact_force): one step; x = [q; v], u = actuator controls (clipped to their limits).

    contact_force is the ground force on each contact point at the start of the step, 3 x n_c
    (world frame, N); ground None leaves contact out. Euler inlines everything (SX); RK4 calls
    the accelerations four times from MX, which keeps its generated C code a quarter the size.
    """
    sym = ca.SX if integrator == "euler" else ca.MX
    x, u = sym.sym("x", art.nq + art.nv), sym.sym("u", art.nu)
    q, v = x[: art.nq], x[art.nq:]
    accelerations = accelerations_function(art, ground)
    q1, v1 = INTEGRATORS[integrator](configuration_rate_function(art), lambda qs, vs: accelerations(qs, vs, u),
                                     normalize_function(art), q, v, dt)
    contacts = ground is not None and bool(art.contacts)
    F = ground_force_function(art, ground)(q, v) if contacts else sym(3, 0)
    return ca.Function("step", [x, u], [ca.vertcat(q1, v1), F], ["x", "u"], ["x_next", "contact_force"],
                       _OPTIONS if sym is ca.SX else {})


@_memo
def ground_force_function(art: Articulation, ground: GroundContact) -> ca.Function:
    """(q, v) -> ground force on each contact point, 3 x n_contacts (world frame, N)."""
    q, v, qs, vs = _symbols(art)
    forces = contact_link_forces(art, ground, qs, vs)[1]
    F = ca.horzcat(*[_col(list(f)) for f in forces]) if forces else ca.SX(3, 0)
    return ca.Function("ground_force", [q, v], [F], ["q", "v"], ["contact_force"], _OPTIONS)

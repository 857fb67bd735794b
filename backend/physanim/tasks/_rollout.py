"""Time stepping for the articulated-figure tasks: compiled rollouts run segment by segment (progress
and stop between segments), and the hybrid step, in which some DOFs follow given trajectories while
the others are integrated under given forces.

The hybrid step, x = [q; v], input u = [h; tau (nv); per stage s: q_m(t+c_s h), v_m(..), a_m(..)] with
stages c = (0, 1/2, 1) for RK4 and (0, 1) for semi-implicit Euler: at every stage the motion-given
entries of (q, v) are replaced by their trajectory, the hybrid dynamics give the accelerations of
the force-given DOFs (and the forces at the motion-given ones), and the step ends on the trajectory.
tau is held over the step (the caller passes its value at the step's midpoint), as simulate holds
actuator controls; with every DOF force-given this is forward dynamics under raw generalized forces.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from physanim import dynamics as D
from physanim.dynamics import functions as fn
from physanim.models import GroundContact, Model
from physanim.progress import Progress, ReportFn, StopFn
from physanim.tasks._dynamics_common import scalar_dofs

SEGMENT_CHUNKS = 16  # chunks of Rollout.CHUNK steps between two progress reports (and stop checks)
STAGES = {"rk4": (0.0, 0.5, 1.0), "euler": (0.0, 1.0)}
RESIMULATION_SUBSTEPS = 4  # RK4 steps per sample interval when a Motion is re-simulated
RESIMULATION_BLOCK = 1024  # sample intervals per evaluation
_rollouts: OrderedDict[tuple, D.Rollout] = OrderedDict()
_windows: OrderedDict[tuple, ca.Function] = OrderedDict()


def cached_rollout(key: tuple, build: Callable[[], ca.Function]) -> D.Rollout:
    """The compiled rollout of a step, built once per process for each structure (model, options)."""
    if key not in _rollouts:
        _rollouts[key] = D.Rollout(build())
        if len(_rollouts) > 32:
            _rollouts.popitem(last=False)
    _rollouts.move_to_end(key)
    return _rollouts[key]


@dataclass
class RolloutRun:
    x: np.ndarray  # (n + 1, nx) states, the first one x0
    contact_force: np.ndarray  # (n, n_c, 3) at the start of each step
    status: str  # succeeded | cancelled | failed
    message: str


def drive_segments(n: int, segment: int, advance: Callable[[int, int], np.ndarray], *, t0: float, dt: float,
                   report: ReportFn, should_stop: StopFn, hint: str = "") -> tuple[int, str, str]:
    """Steps 0..n in segments: advance(done, stop) computes steps done..stop and returns their new states;
    between segments, progress and a stop check; the first non-finite state ends it. Returns (steps
    done, status, message): succeeded | cancelled | failed."""
    done = 0
    while done < n:
        if should_stop():
            return done, "cancelled", f"stopped after {done} of {n} steps"
        stop = min(n, done + segment)
        bad = ~np.isfinite(advance(done, stop)).all(axis=1)
        if bad.any():
            first = done + int(np.argmax(bad))  # the last finite state is the one after step `first - 1`
            return first, "failed", f"the state became non-finite at t = {t0 + (first + 1) * dt:.6g} s{hint}"
        done = stop
        report(Progress(iteration=done, message=f"t = {t0 + done * dt:.4g} s of {t0 + n * dt:.4g} s"))
    return done, "succeeded", f"completed {n} steps"


def run_rollout(rollout: D.Rollout, x0: np.ndarray, inputs: np.ndarray, *, t0: float, dt: float,
                report: ReportFn, should_stop: StopFn) -> RolloutRun:
    """Step from x0 through every row of inputs, reporting progress and honouring a stop between segments."""
    n = inputs.shape[0]
    X, F = np.empty((n + 1, rollout.nx)), np.empty((n, rollout.nc, 3))
    X[0] = x0

    def advance(done: int, stop: int) -> np.ndarray:
        X[done + 1:stop + 1], F[done:stop] = rollout(X[done], inputs[done:stop])
        return X[done + 1:stop + 1]

    done, status, message = drive_segments(
        n, D.Rollout.CHUNK * SEGMENT_CHUNKS, advance, t0=t0, dt=dt, report=report, should_stop=should_stop,
        hint=f"; the time step {dt:g} s is probably too long for this figure's stiffness")
    return RolloutRun(X[:done + 1], F[:done], status, message)


# --- the hybrid step ----------------------------------------------------------------------------


def _ground_external_forces(model: Model, ground: GroundContact | None, q: ca.MX, v: ca.MX) -> tuple[ca.MX, ca.MX]:
    """Ground forces as external spatial forces per body (6 x n_bodies, world) and per contact point (3 x n_c)."""
    art = D.articulation(model)
    bodies = list(art.bodies)
    if ground is None or not art.contacts:
        return ca.MX.zeros(6, len(bodies)), ca.MX(3, 0)
    position, _ = fn.contact_function(art)(q, v)
    force = fn.ground_force_function(art, ground)(q, v)
    columns = [ca.MX.zeros(6, 1) for _ in bodies]
    for k, c in enumerate(art.contacts):
        p, f = position[:, k], force[:, k]
        columns[bodies.index(c.body)] += ca.vertcat(ca.cross(p, f), f)
    return ca.horzcat(*columns), force


def hybrid_function(model: Model, motion_mask: tuple[bool, ...], ground: GroundContact | None) -> ca.Function:
    """(q, v, tau_given, a_given) -> (a, tau, contact_force): hybrid dynamics with the spring-damper ground."""
    art = D.articulation(model)
    q, v = ca.MX.sym("q", model.nq), ca.MX.sym("v", model.nv)
    tau, a = ca.MX.sym("tau_given", model.nv), ca.MX.sym("a_given", model.nv)
    f_ext, force = _ground_external_forces(model, ground, q, v)
    a_out, tau_out = fn.hybrid_dynamics_function(art, motion_mask)(q, v, tau, a, f_ext)
    return ca.Function("hybrid_ground", [q, v, tau, a], [a_out, tau_out, force],
                       ["q", "v", "tau_given", "a_given"], ["a", "tau", "contact_force"])


def forward_function(model: Model, ground: GroundContact | None) -> ca.Function:
    """(q, v, tau) -> a: forward dynamics (ABA) under raw generalized forces and the ground."""
    q, v, tau = ca.MX.sym("q", model.nq), ca.MX.sym("v", model.nv), ca.MX.sym("tau", model.nv)
    f_ext, _ = _ground_external_forces(model, ground, q, v)
    a = fn.forward_dynamics_function(D.articulation(model))(q, v, tau, f_ext)
    return ca.Function("forward_ground", [q, v, tau], [a], ["q", "v", "tau"], ["a"])


def hybrid_step(model: Model, motion_mask: tuple[bool, ...], ground: GroundContact | None,
                integrator: str) -> ca.Function:
    """(x, u) -> (x_next, contact_force): one hybrid step (see the module's docstring for u)."""
    art = D.articulation(model)
    nq, nv = model.nq, model.nv
    to_q = scalar_dofs(model)
    motion = [k for k in range(nv) if motion_mask[k]]
    nm, stages = len(motion), STAGES[integrator]
    keep_q, keep_v = np.ones(nq), np.ones(nv)
    put_q, put_v = np.zeros((nq, nm)), np.zeros((nv, nm))
    for j, k in enumerate(motion):
        keep_q[to_q[k]], keep_v[k] = 0.0, 0.0
        put_q[to_q[k], j], put_v[k, j] = 1.0, 1.0
    keep_q, keep_v, put_q, put_v = (ca.DM(m) for m in (keep_q, keep_v, put_q, put_v))
    x = ca.MX.sym("x", nq + nv)
    u = ca.MX.sym("u", 1 + nv + 3 * nm * len(stages))
    dt, tau = u[0], u[1:1 + nv]  # the step is an input: one compiled rollout serves every step length
    given = [u[1 + nv + 3 * nm * s: 1 + nv + 3 * nm * (s + 1)] for s in range(len(stages))]
    dynamics = hybrid_function(model, motion_mask, ground)
    rate, normalize = fn.configuration_rate_function(art), fn.normalize_function(art)

    def on_path(q: ca.MX, v: ca.MX, s: int) -> tuple[ca.MX, ca.MX]:
        g = given[s]
        return keep_q * q + ca.mtimes(put_q, g[:nm]), keep_v * v + ca.mtimes(put_v, g[nm:2 * nm])

    def derivative(q: ca.MX, v: ca.MX, s: int) -> tuple[ca.MX, ca.MX]:
        q, v = on_path(q, v, s)
        a = dynamics(q, v, tau, ca.mtimes(put_v, given[s][2 * nm:]))[0]
        return rate(q, v), a

    q0, v0 = on_path(x[:nq], x[nq:], 0)
    if integrator == "euler":
        _, a = derivative(q0, v0, 0)
        v1 = v0 + dt * a
        q1 = normalize(q0 + dt * rate(q0, v1))
    else:
        k1q, k1v = derivative(q0, v0, 0)
        k2q, k2v = derivative(q0 + dt / 2 * k1q, v0 + dt / 2 * k1v, 1)
        k3q, k3v = derivative(q0 + dt / 2 * k2q, v0 + dt / 2 * k2v, 1)
        k4q, k4v = derivative(q0 + dt * k3q, v0 + dt * k3v, 2)
        q1 = normalize(q0 + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q))
        v1 = v0 + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    q1, v1 = on_path(q1, v1, len(stages) - 1)
    force = dynamics(q0, v0, tau, ca.mtimes(put_v, given[0][2 * nm:]))[2]
    return ca.Function("hybrid_step", [x, u], [ca.vertcat(q1, v1), force], ["x", "u"], ["x_next", "contact_force"])


def hybrid_rollout(model: Model, motion_mask: tuple[bool, ...], ground: GroundContact | None,
                   integrator: str) -> D.Rollout:
    key = ("hybrid", D.articulation(model).key, motion_mask, ground.model_dump_json() if ground else None, integrator)
    return cached_rollout(key, lambda: hybrid_step(model, motion_mask, ground, integrator))


def hybrid_inputs(step_times: np.ndarray, dt: float, integrator: str, tau_at: Callable[[np.ndarray], np.ndarray],
                  motion_at: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]) -> np.ndarray:
    """The input rows of the hybrid step, one per step starting at step_times: tau at the midpoints, the
    motion-given DOFs' (q, v, a) at each stage."""
    blocks = [np.full((len(step_times), 1), dt), tau_at(step_times + dt / 2)]
    for c in STAGES[integrator]:
        blocks += list(motion_at(step_times + c * dt))
    return np.hstack(blocks)


# --- re-simulation of a Motion, one sample interval at a time ------------------------------------


def _window(model: Model, ground: GroundContact | None) -> ca.Function:
    """RESIMULATION_SUBSTEPS RK4 steps under raw generalized forces, compiled once per (model, ground)."""
    key = (D.articulation(model).key, ground.model_dump_json() if ground else None)
    if key not in _windows:
        step = hybrid_step(model, (False,) * model.nv, ground, "rk4")
        _windows[key] = D.compile_function(step.mapaccum("window", RESIMULATION_SUBSTEPS))
        if len(_windows) > 32:
            _windows.popitem(last=False)
    _windows.move_to_end(key)
    return _windows[key]


def resimulation_defect(model: Model, ground: GroundContact | None, times: np.ndarray, x: np.ndarray,
                        tau: np.ndarray, *, report: ReportFn, should_stop: StopFn) -> float | None:
    """Forward dynamics from each sample's state (x = [q; v]) over its interval to the next sample, under
    the generalized forces tau (N, nv) interpolated linearly between samples (and the ground, when given):
    max |q_end - q_next| over the intervals. Local, so an unstable motion (a figure balancing) does not
    make it grow the way one open-loop re-simulation of the whole would. None when stopped."""
    nq, nv, m = model.nq, model.nv, RESIMULATION_SUBSTEPS
    window = _window(model, ground)
    worst = 0.0
    for start in range(0, len(times) - 1, RESIMULATION_BLOCK):
        if should_stop():
            return None
        k = np.arange(start, min(len(times) - 1, start + RESIMULATION_BLOCK))
        h = (times[k + 1] - times[k]) / m
        s = (np.arange(m) + 0.5) / m  # midpoints of the substeps, as fractions of the interval
        forces = tau[k, None, :] * (1 - s)[None, :, None] + tau[k + 1, None, :] * s[None, :, None]
        u = np.concatenate([np.repeat(h, m)[:, None], forces.reshape(-1, nv)], axis=1)
        states = np.array(window.map(len(k))(x[k].T, u.T)[0])[:, m - 1::m].T
        block = float(np.max(np.abs(states[:, :nq] - x[k + 1, :nq])))
        if not np.isfinite(block):
            return float("inf")
        worst = max(worst, block)
        report(Progress(iteration=int(k[-1]) + 1, message=f"re-simulation: interval {k[-1] + 1} of {len(times) - 1}"))
    return worst

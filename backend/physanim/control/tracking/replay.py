"""Closed-loop replay of a motion on any figure: a floating base, too few actuators, feet on the ground.

A motion made elsewhere (a spacetime optimum with its feet held exactly on the floor, an inverse-
dynamics motion, a transition) is not a motion of the simulation: its ground is rigid, its torques
are piecewise-smooth samples, and the simulated ground is a spring. Replayed open loop its torques
drift (the Luxo jump lands 4-46 cm off, the squat falls over). The replay controller is

    u_k = u_nom,k + K_k (x_nom,k - x_k), held over the simulation step k (zero-order hold),

where (x_nom, u_nom) is the iLQR nominal of the simulated plant near the reference and K the time-
varying LQR gains about it (control/lqr.py): the nominal is a motion the simulation can make, with
its contact forces arising where the reference held its feet, and the gains are what corrects a
heavier body or a push. After the reference ends its last state is held (the acrobot balances).

The design is made on the model as declared; a `mismatch` changes only the simulated world (body
masses, pushes), so the replay shows what feedback absorbs. The open-loop replay of the reference's
own torques in the same simulated world is reported beside it, and both are ghosts in the Motion.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from physanim import cache
from physanim.control.lqr import Design, riccati
from physanim.control.paths import sample_curve
from physanim.control.tracking.declaration import TrackingScenario
from physanim.control.tracking.stages import contact_events, horizons, staged_ilqr
from physanim.dynamics.api import body_poses
from physanim.dynamics.compile import compile_function
from physanim.dynamics.figure import Figure
from physanim.dynamics.integrators import INTEGRATORS
from physanim.models.schema import Model
from physanim.motion import Motion
from physanim.motion.build import articulated_motion, contact_series, figure_ghost, frames, step_report
from physanim.progress import Progress, ReportFn, StopFn
from physanim.simulation import ArticulatedPlant, Rollout, drive
from physanim.simulation.plant import wrench
from physanim.simulation.rollout import CHUNK
from physanim.simulation.step import Layout, Step

ILQR_TOLERANCE = 1e-6  # relative cost decrease below which iLQR stops (the jump still gains mm at 1e-5)
INITIAL_SERVO_RAD = 0.2  # the joint servo that may start iLQR gives full torque at this error
INITIAL_SERVO_DAMPING_S = 0.02  # kd / kp of that servo (stiffer damping is unstable on light feet at 1 ms)


@dataclass(frozen=True)
class ReplayPlant:
    """A figure on its ground, compiled for replay: the feedback step rolled out, and its Jacobians."""

    plant: ArticulatedPlant
    rollout: Rollout  # x, [x_nom; u_nom; K (column-major); pushes (3 per body)] -> x_next, [u applied; contacts]
    jacobian: Any  # CHUNK-wide map of (x, u) -> (dx_next/dx, dx_next/du), compiled
    dt: float

    @property
    def nx(self) -> int:
        return self.plant.nq + self.plant.nv

    def inputs(self, X: np.ndarray, U: np.ndarray, K: np.ndarray, pushes: np.ndarray | None = None, *,
               fallback: bool = False) -> np.ndarray:
        """The rollout's rows; `fallback`: a joint servo replaces K while the contacts differ from the nominal's."""
        n = len(U)
        nb = len(self.plant.figure.bodies)
        P = np.zeros((n, 3 * nb)) if pushes is None else pushes
        return np.hstack([X[:n], U, K.transpose(0, 2, 1).reshape(n, -1), P, np.full((n, 1), float(fallback))])

    def run(self, x0: np.ndarray, X: np.ndarray, U: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States (N+1, nx) and applied controls (N, nu) of u = U + K (X - x) from x0."""
        Xs, Y = self.rollout(x0, self.inputs(X, U, K))
        return np.vstack([x0, Xs]), Y[:, :self.plant.nu]

    def jacobians(self, X: np.ndarray, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n, nx, nu = len(U), self.nx, self.plant.nu
        A, B = np.empty((n, nx, nx)), np.empty((n, nx, nu))
        for start in range(0, n, CHUNK):
            stop = min(n, start + CHUNK)
            xs, us = np.zeros((nx, CHUNK)), np.zeros((nu, CHUNK))
            xs[:, :stop - start], us[:, :stop - start] = X[start:stop].T, U[start:stop].T
            xs[:, stop - start:] = X[stop - 1][:, None]
            a, b = self.jacobian(xs, us)
            A[start:stop] = np.array(a).reshape(nx, CHUNK, nx).transpose(1, 0, 2)[:stop - start]
            B[start:stop] = np.array(b).reshape(nx, CHUNK, nu).transpose(1, 0, 2)[:stop - start]
        return A, B


def replay_plant(model: Model, dt: float) -> ReplayPlant:
    """The compiled replay plant of a model on its ground (built once per process and structure)."""
    figure = Figure.of(model)
    plant = ArticulatedPlant(figure, figure.model.ground)
    return cache.memo("control.replay_plants", (plant.key, dt), lambda: _build(plant, dt), size=8)


def _build(plant: ArticulatedPlant, dt: float) -> ReplayPlant:
    figure, nq, nv, nu = plant.figure, plant.nq, plant.nv, plant.nu
    nx, nb = nq + nv, len(figure.bodies)
    q, v, u, push = ca.SX.sym("q", nq), ca.SX.sym("v", nv), ca.SX.sym("u", nu), ca.SX.sym("push", 3, nb)
    f_ext = ca.SX.zeros(6, nb)
    for k, body in enumerate(figure.bodies):
        f_ext[:, k] = wrench(plant.point(q, v, (body, (0.0, 0.0, 0.0)))[0], push[:, k])
    accelerations = ca.Function("replay_accelerations", [q, v, u, push],
                                [plant.accelerations(q, v, u=u, f_ext=f_ext)], {"cse": True})
    x, w = ca.MX.sym("x", nx), ca.MX.sym("w", nx + nu + nu * nx + 3 * nb + 1)
    x_nom, u_nom = w[:nx], w[nx:nx + nu]
    gains = ca.reshape(w[nx + nu:nx + nu + nu * nx], nu, nx)
    pushes = ca.reshape(w[nx + nu + nu * nx:nx + nu + nu * nx + 3 * nb], 3, nb)

    def advance(x: ca.MX, u: ca.MX, pushes: ca.MX) -> ca.MX:
        q1, v1, _ = INTEGRATORS["rk4"](lambda c, q, v, s: (accelerations(q, v, u, pushes), s), plant.qdot,
                                       plant.normalize, x[:nq], x[nq:], ca.MX(0, 1), dt)
        return ca.vertcat(q1, v1)

    # the gains were computed for the nominal's contacts at this time; where the figure's own contacts differ
    # (it took off or touched down a few ms early or late) they would act on the wrong dynamics, so a joint
    # servo, which knows no contacts, takes over until the contacts agree again
    if plant.contacts:
        touching = figure.contact_function()(x[:nq], x[nq:])[0][1, :] < 0
        nominal_touching = figure.contact_function()(x_nom[:nq], x_nom[nq:])[0][1, :] < 0
        agree = ca.logic_or(ca.mmin(touching == nominal_touching), w[-1] == 0)
        gains = ca.if_else(agree, gains, ca.DM(_servo_gains(figure, 1)[0]))
    control = u_nom + ca.mtimes(gains, x_nom - x)
    applied = ca.vertcat(*[ca.fmin(ca.fmax(control[k], d.lower), d.upper) for k, d in enumerate(figure.drives)])
    contacts = ca.vec(plant.contact_forces(x[:nq], x[nq:]))
    step = ca.Function("replay_step", [x, w], [advance(x, control, pushes), ca.vertcat(applied, contacts)],
                       ["x", "w"], ["x_next", "y"])
    layout_w = Layout.of([("x_nominal", nx), ("u_nominal", nu), ("gains", nu * nx), ("pushes", 3 * nb),
                          ("servo_on_contact_mismatch", 1)])
    layout_y = Layout.of([("controls", nu), ("contact_force", int(contacts.numel()))])
    rollout = Rollout(Step(step, Layout.of([("q", nq), ("v", nv)]), layout_w, layout_y, dt))
    xs, us = ca.MX.sym("x", nx), ca.MX.sym("u", nu)
    x_next = advance(xs, us, ca.MX.zeros(3, nb))
    jac = ca.Function("replay_linearization", [xs, us], [ca.jacobian(x_next, xs), ca.jacobian(x_next, us)])
    return ReplayPlant(plant, rollout, compile_function(jac.map(CHUNK, "serial")), dt)


# -- the reference, sampled at the simulation's steps

def reference_arrays(fig: Any, figure: Figure, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """X_ref (N+1, nx) from the reference's coordinates (its cubic or linear interpolant and its rate; a
    coordinate it lacks holds q0) and U_ref (N, nu) from its torques (linear; zero where it has none)."""
    ref = fig.reference
    times = np.asarray(ref.times)
    q = np.empty((len(t), figure.nq))
    v = np.empty((len(t), figure.nv))
    for k, c in enumerate(figure.coordinates):
        if c in ref.coordinates:
            value, rate, _ = sample_curve(times, np.asarray(ref.coordinates[c])[:, None], t, ref.interpolation)
            q[:, k], v[:, k] = value[:, 0], rate[:, 0]
        else:
            q[:, k], v[:, k] = fig.q0.get(c, 0.0), 0.0
    torques = ref.torques or {}
    U = np.zeros((len(t) - 1, figure.nu))
    for k, (name, actuator) in enumerate(zip(figure.actuators, figure.drives, strict=True)):
        if name in torques:
            U[:, k] = np.interp(t[:-1], times, torques[name]) / actuator.gear
    return np.hstack([q, v]), U


def weights(fig: Any, figure: Figure, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Q and R per simulation step and the final Qf, from the figure's `lqr` weights per second of the running
    cost: each coordinate's error and rate, each control over its limit."""
    w = fig.lqr
    state = np.concatenate([np.full(figure.nq, w.position), np.full(figure.nv, w.velocity)])
    limits = np.array([max(abs(d.lower), abs(d.upper), 1e-3) for d in figure.drives])
    return np.diag(state * dt), np.diag(w.effort / limits**2 * dt), np.diag(state * w.final)


def _servo_gains(figure: Figure, n: int) -> np.ndarray:
    """A stiff joint servo on every actuated coordinate, in the feedback form K (n, nu, nx)."""
    K = np.zeros((n, figure.nu, figure.nq + figure.nv))
    for i, d in enumerate(figure.drives):
        kp = max(abs(d.lower), abs(d.upper)) / INITIAL_SERVO_RAD
        K[:, i, figure.scalar_dofs[d.v_index]] = kp
        K[:, i, figure.nq + d.v_index] = kp * INITIAL_SERVO_DAMPING_S
    return K


def design(fig: Any, replay: ReplayPlant, x0: np.ndarray, X_ref: np.ndarray, U_ref: np.ndarray, *,
           report: ReportFn, should_stop: StopFn) -> Design:
    """The nominal and its gains, kept per process for this figure, reference and weights (a re-run with
    another mismatch designs nothing); a design cut short by a stop is not kept."""
    key = hashlib.sha256(json.dumps([replay.plant.key, replay.dt, fig.lqr.model_dump()], default=str).encode()
                         + x0.tobytes() + X_ref.tobytes() + U_ref.tobytes()).hexdigest()
    designs = cache.store("control.replay_designs", size=8)
    if key in designs:
        return designs.get(key, lambda: None)  # type: ignore[arg-type, return-value]
    plan = _design(fig, replay, x0, X_ref, U_ref, report=report, should_stop=should_stop)
    return plan if should_stop() else designs.get(key, lambda: plan)


def _design(fig: Any, replay: ReplayPlant, x0: np.ndarray, X_ref: np.ndarray, U_ref: np.ndarray, *,
            report: ReportFn, should_stop: StopFn) -> Design:
    figure = replay.plant.figure
    Q, R, Qf = weights(fig, figure, replay.dt)
    A, B = replay.jacobians(X_ref[:-1], U_ref)
    about_reference = riccati(A, B, Q, R, Qf)[0]
    # iLQR starts from whichever tracks best: the reference's torques open loop (a plan with margins is nearly
    # a motion of the simulation already), the LQR about the reference itself (linearized where the
    # reference's feet touch the floor without pressing it, so it knows no contact), or a stiff joint servo
    # (which keeps a standing figure on its feet long enough to linearize it where it presses the floor)
    starts = [np.zeros_like(about_reference), about_reference, _servo_gains(figure, len(U_ref))]
    costs = [_cost(*replay.run(x0, X_ref, U_ref, K), X_ref, U_ref, Q, R, Qf) for K in starts]
    K0 = starts[int(np.nanargmin(np.where(np.isfinite(costs), costs, np.inf)))] if np.isfinite(costs).any() \
        else about_reference
    iterations = fig.lqr.iterations

    def progress(k: int, cost: float) -> None:
        report(Progress(iteration=k, objective=cost, message=f"iLQR iteration {k} of at most {iterations}: "
                                                             f"cost {cost:.4g}"))
    if iterations == 0:
        X, U = replay.run(x0, X_ref, U_ref, K0)
        return Design(X_ref, U_ref, about_reference, _cost(X, U, X_ref, U_ref, Q, R, Qf), 0, [])
    limits = (np.array([d.lower for d in figure.drives]), np.array([d.upper for d in figure.drives]))
    ends = horizons(contact_events(figure, X_ref, replay.dt), len(U_ref), replay.dt)
    return staged_ilqr(replay.run, replay.jacobians, x0, X_ref, U_ref, Q, R, Qf, K0=K0, ends=ends, fill=K0,
                       iterations=iterations, limits=limits, tol=ILQR_TOLERANCE, should_stop=should_stop,
                       on_iteration=progress)


def _cost(X: np.ndarray, U: np.ndarray, X_ref: np.ndarray, U_ref: np.ndarray, Q: np.ndarray, R: np.ndarray,
          Qf: np.ndarray) -> float:
    dx, du, e = X[:-1] - X_ref[:-1], U - U_ref, X[-1] - X_ref[-1]
    return float(0.5 * np.einsum("ki,ij,kj->", dx, Q, dx) + 0.5 * np.einsum("ki,ij,kj->", du, R, du)
                 + 0.5 * e @ Qf @ e)


# -- the simulated world, and what the replay did in it

def simulated_model(model: Model, fig: Any) -> Model:
    """The model the simulation runs: masses and inertias scaled where the mismatch says."""
    scales = fig.mismatch.masses if fig.mismatch else {}
    if not scales:
        return model
    bodies = [b.model_copy(update={"mass": b.mass * scales[b.name], "inertia": [i * scales[b.name] for i in
                                                                                 b.inertia]})
              if b.name in scales else b for b in model.bodies]
    return model.model_copy(update={"bodies": bodies})


def push_inputs(fig: Any, figure: Figure, t: np.ndarray) -> np.ndarray:
    """The pushes at each step's start, (N, 3 per body): a force on a body's origin over its window."""
    P = np.zeros((len(t), 3 * len(figure.bodies)))
    for push in fig.mismatch.pushes if fig.mismatch else ():
        k = figure.bodies.index(push.body)
        on = (t >= push.start) & (t < push.start + push.duration)
        P[on, 3 * k:3 * k + 3] += push.force
    return P


@dataclass
class Played:
    X: np.ndarray  # (n+1, nx)
    controls: np.ndarray  # (n, nu)
    contacts: np.ndarray  # (n+1, n_contacts, 3)
    status: str
    message: str


def play(replay: ReplayPlant, x0: np.ndarray, X: np.ndarray, U: np.ndarray, K: np.ndarray, P: np.ndarray, *,
         report: ReportFn, should_stop: StopFn, fallback: bool = True) -> Played:
    """u = U + K (X - x) from x0 in the simulated world; `fallback`: the joint servo where contacts differ."""
    run = drive(replay.rollout, x0, replay.inputs(X, U, K, P, fallback=fallback), dt=replay.dt, report=report,
                should_stop=should_stop, segment=max(1, int(round(1.0 / replay.dt))))
    nu, plant = replay.plant.nu, replay.plant
    steps, names = run.steps, plant.contacts
    F = np.zeros((steps + 1, len(names), 3))
    if names and steps:
        F[:steps] = run.y[:, nu:].reshape(steps, len(names), 3)
        F[steps] = np.array(plant.contact_forces(run.x[-1, :plant.nq], run.x[-1, plant.nq:])).T
    return Played(run.x, run.y[:, :nu], F, run.status, run.message)


def _body_errors(figure: Figure, q: np.ndarray, q_ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: the largest distance of a body's origin from its place in the reference (m), and the
    root body's own distance (the base of a floating figure)."""
    a, b = body_poses(figure, q), body_poses(figure, q_ref)
    gaps = np.stack([np.linalg.norm(a[n][0] - b[n][0], axis=1) for n in figure.bodies], axis=1)
    return gaps.max(axis=1), gaps[:, 0]


def replay_figure(spec: TrackingScenario, *, report: ReportFn, should_stop: StopFn, started: float) -> Motion:
    """Design the replay of the scene's one 'lqr' figure, play it and the open-loop replay, build the Motion."""
    fig, dt = spec.replayed, spec.dt
    figure = Figure.of(fig.model)
    n = int(round(spec.duration / dt))
    t = np.arange(n + 1) * dt
    X_ref, U_ref = reference_arrays(fig, figure, t)
    x0 = X_ref[0].copy()
    for c, value in fig.q0.items():
        x0[figure.coordinates.index(c)] = value
    designed = replay_plant(fig.model, dt)
    plan = design(fig, designed, x0, X_ref, U_ref, report=report, should_stop=should_stop)
    world = replay_plant(simulated_model(fig.model, fig), dt)
    P = push_inputs(fig, figure, t[:-1])
    closed = play(world, x0, plan.X, plan.U, plan.K, P, report=report, should_stop=should_stop)
    # the reference's torques alone: no gains, and no servo where the contacts differ (with it, the "open
    # loop" replay was servoed whenever it took off or landed off the reference's schedule)
    opened = play(world, x0, X_ref, U_ref, np.zeros_like(plan.K), P, report=lambda p: None, should_stop=should_stop,
                  fallback=False)
    return _motion(fig, figure, spec, t, X_ref, plan, closed, opened, started)


def _motion(fig: Any, figure: Figure, spec: TrackingScenario, t: np.ndarray, X_ref: np.ndarray, plan: Design,
            closed: Played, opened: Played, started: float) -> Motion:
    nq, name = figure.nq, fig.name
    steps = len(closed.X) - 1
    q, q_ref = closed.X[:, :nq], X_ref[:steps + 1, :nq]
    base = set(figure.floating_base_dofs)
    joints = [figure.scalar_dofs[k] for k in range(figure.nv) if k not in base]
    joint_error = np.linalg.norm(q[:, joints] - q_ref[:, joints], axis=1) if joints else np.zeros(steps + 1)
    body_error, base_error = _body_errors(figure, q, q_ref)
    n_open = len(opened.X) - 1
    open_error, open_base = _body_errors(figure, opened.X[:, :nq], X_ref[:n_open + 1, :nq])
    per_joint = np.sqrt(np.mean((q[:, joints] - q_ref[:, joints]) ** 2, axis=0)) if joints else np.zeros(1)
    validity = {
        f"{name}.rms_error_rad": float(np.sqrt(np.mean(joint_error**2))),
        f"{name}.max_joint_rms_error_rad": float(per_joint.max()),
        f"{name}.max_error_rad": float(joint_error.max()), f"{name}.final_error_rad": float(joint_error[-1]),
        f"{name}.rms_body_error_m": float(np.sqrt(np.mean(body_error**2))),
        f"{name}.final_body_error_m": float(body_error[-1]), f"{name}.final_base_error_m": float(base_error[-1]),
        f"{name}.open_loop.rms_body_error_m": float(np.sqrt(np.mean(open_error**2))),
        f"{name}.open_loop.final_body_error_m": float(open_error[-1]),
        f"{name}.open_loop.final_base_error_m": float(open_base[-1]),
        f"{name}.nominal_final_base_error_m": float(_body_errors(figure, plan.X[-1:, :nq], X_ref[-1:, :nq])[1][0]),
        f"{name}.design_iterations": float(plan.iterations),
    }
    if figure.contacts:  # only contact points meet the floor: a body origin below it went through
        validity[f"{name}.lowest_body_origin_m"] = float(min(p[:, 1].min() for p, _ in body_poses(figure, q).values()))
    if opened.status != "succeeded":
        validity[f"{name}.open_loop.failed_at_s"] = float(n_open * spec.dt)
    idx = frames(steps + 1, spec.dt)
    controls = np.vstack([closed.controls, closed.controls[-1:]]) if steps else np.zeros((1, figure.nu))
    forces = {a: controls[idx, k] * d.gear for k, (a, d) in enumerate(zip(figure.actuators, figure.drives,
                                                                          strict=True))}
    forces |= {f"error:{name}": joint_error[idx], f"body_error:{name}": body_error[idx]}
    forces |= {k: v[idx] for k, v in contact_series(figure.contacts, closed.contacts, figure.planar).items()}
    solver = step_report("time-varying LQR replay (iLQR nominal)", closed.status, steps,
                         time.perf_counter() - started, closed.message if closed.status != "succeeded" else
                         f"designed in {plan.iterations} iLQR iterations; replayed {steps} steps")
    motion = articulated_motion("tracking", figure, t[idx], q[idx], forces, solver, validity)
    motion.ghosts.append(figure_ghost("reference", "the reference", figure, X_ref[idx, :nq]))
    kept = idx[idx <= n_open]
    held = np.vstack([opened.X[kept, :nq], np.repeat(opened.X[-1:, :nq], len(idx) - len(kept), axis=0)])
    motion.ghosts.append(figure_ghost("open_loop", "its torques open loop", figure, held))
    return motion



"""Transitions between given motions (Rose, Guenter, Bodenheimer & Cohen, SIGGRAPH'96): leave clip A
at one time, enter clip B at another, and in between a motion of control-point splines (the bspline
transcription) that matches both clips' positions and velocities at the seams and needs the least
torque, found by the spacetime engine with the clips' stance feet held.

The schedule comes from the clips: the points that carry A at the seam stay on the ground, and the
points on the ground in B at its seam are set down (a soft landing) halfway, when they differ. Clip
B is moved along the floor (and, when it stands, up or down by what its feet sink) to where the
transition brings the figure: the root's horizontal (and vertical) position at the end is free.

Two baselines are computed over the same samples: a linear cross-fade of A (played on past the
seam) into B (played from before its seam), and the cubic Hermite interpolation of the seams'
positions and velocities. `needs` gives what any of the three motions asks of the figure: inverse
dynamics, with the contact forces at the schedule's points that explain the root's motion as far
as possible (normal forces pushing only) and then need the least torque; what they cannot explain
is the unexplained base force.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import lsq_linear

from physanim.dynamics.figure import Figure
from physanim.models.schema import Model
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime import solve as engine
from physanim.spacetime.clips import IN_CONTACT_M, Clip, contact_heights, ground_contacts
from physanim.spacetime.problem import Phase, Problem
from physanim.spacetime.solve import Solution
from physanim.spacetime.terms import contact_inverse_dynamics
from physanim.spacetime.transcription import Guess, default_layout
from physanim.spacetime.transcription.base import force_layout

BASE_WEIGHT = 1e3  # the root's equations first, then the least torque
LEVEL_M = 1e-6  # held points this close in height stand level
GIVE_MARGIN_M = 1e-3


@dataclass(frozen=True)
class Seams:
    """What the transition starts from and ends at, and its contact schedule."""

    q_leave: np.ndarray
    v_leave: np.ndarray
    q_enter: np.ndarray  # clip B's own, before it is moved
    v_enter: np.ndarray
    leaving: list[str]  # points holding A at its seam
    entering: list[str]  # points on the ground in B at its seam
    free: list[int]  # coordinates free at the end: the root's translation that moves clip B
    give: float  # m a held point may sink or rise: a foot a soft ground left tilted rolls flat on both points


def seams(model: Model, a: Clip, leave: float, b: Clip, enter: float) -> Seams:
    figure = Figure.of(model)
    qa, va, _ = a.state(leave)
    qb, vb, _ = b.state(enter)
    leaving, entering = ground_contacts(figure, qa), ground_contacts(figure, qb)
    root = model.bodies[0].joint
    free = []
    if root.type == "planar" and model.bodies[0].parent is None:
        names = model.coordinate_names()
        free = [names.index(f"{root.name}_x")] + ([names.index(f"{root.name}_y")] if entering else [])
    return Seams(qa, va, qb, vb, leaving, entering, free, max(tilt(figure, qa, leaving), tilt(figure, qb, entering)))


def tilt(figure: Figure, q: np.ndarray, points: list[str]) -> float:
    """The give (m) that lets each body's held points come level: half the spread of their heights, and a
    millimetre (none when they are level). Held on one point instead, a foot is a pivot: a planar figure
    then balances only by whirling its limbs (the walk's transition turned its swinging foot two turns)."""
    h = dict(zip(figure.contacts, contact_heights(figure, q), strict=True))
    spread = 0.0
    for body in {figure.contact_body[c] for c in points}:
        z = [h[c] for c in points if figure.contact_body[c] == body]
        spread = max(spread, max(z) - min(z))
    return 0.5 * spread + GIVE_MARGIN_M if spread > LEVEL_M else 0.0


def declare(model: Model, s: Seams, *, steps: int, duration: float | None, min_duration: float | None,
            max_duration: float | None) -> Problem:
    """The spacetime problem of the transition."""
    names, velocities = model.coordinate_names(), model.velocity_names()
    two = sorted(s.leaving) != sorted(s.entering)
    counts = [steps // 2, steps - steps // 2] if two else [steps]
    parts = len(counts)

    def timing() -> dict:
        if duration is not None:
            return {"duration": duration / parts}
        return {"min_duration": min_duration / parts, "max_duration": max_duration / parts}  # type: ignore[operator]

    phases = [Phase(name="leave" if two else "transition", contacts=s.leaving, steps=counts[0], impact=False,
                    **timing())]
    if two:
        phases.append(Phase(name="enter", contacts=s.entering, steps=counts[1], impact=False, **timing()))
    end_q = {n: float(s.q_enter[k]) for k, n in enumerate(names) if k not in s.free}
    pinned = independent_velocities(Figure.of(model), s.q_enter, s.entering)
    constraints: list[dict] = [
        {"type": "pose", "name": "seam A", "at": "start", "q": dict(zip(names, s.q_leave.tolist(), strict=True)),
         "v": dict(zip(velocities, s.v_leave.tolist(), strict=True))},
        {"type": "pose", "name": "seam B", "at": "end", "q": end_q,
         "v": {velocities[k]: float(s.v_enter[k]) for k in pinned}},
        {"type": "torque_limits"}]
    if limits := seam_limits(model, s):
        constraints.append({"type": "joint_limits", "limits": {k: list(v) for k, v in limits.items()}})
    figure = Figure.of(model)
    if figure.contacts:
        lowest = min(0.0, *(float(contact_heights(figure, q).min()) for q in (s.q_leave, s.q_enter)))
        constraints.append({"type": "ground_clearance", "min_height": max(-0.05, lowest - s.give - 0.001)})
    objectives = [{"type": "torque_squared"}] + ([{"type": "duration", "weight": 1.0}] if duration is None else [])
    return Problem.model_validate({"model": model.model_dump(), "phases": [p.model_dump() for p in phases],
                                   "constraints": constraints, "objectives": objectives,
                                   "contact_height": "as_posed", "ground_give": s.give})


def seam_limits(model: Model, s: Seams) -> dict[str, tuple[float, float]]:
    """The model's joint limits, widened to hold both seams (a clip may stand a little past them)."""
    names = model.coordinate_names()
    out = {}
    for body in model.bodies:
        j = body.joint
        if j.lower is not None and j.upper is not None and j.name in names:
            k = names.index(j.name)
            out[j.name] = (min(j.lower, s.q_leave[k], s.q_enter[k]), max(j.upper, s.q_leave[k], s.q_enter[k]))
    return out


def limit_excess(model: Model, s: Seams, q: np.ndarray) -> float:
    """The largest distance (rad or m) a motion q (N, nq) goes past the joint limits (seam-widened)."""
    names, worst = model.coordinate_names(), 0.0
    for name, (lo, hi) in seam_limits(model, s).items():
        z = q[:, names.index(name)]
        worst = max(worst, float(np.max(lo - z, initial=0.0)), float(np.max(z - hi, initial=0.0)))
    return worst


def independent_velocities(figure: Figure, q: np.ndarray, points: list[str]) -> list[int]:
    """The velocities the end pose pins: the last node holds the stance points at rest already, which
    fixes some (pinning those too would repeat rows, which leaves IPOPT's multipliers undetermined and
    stalls it). Root velocities first, then the joints', while each adds a rank."""
    if not points:
        return list(range(figure.nv))
    v = ca.SX.sym("v", figure.nv)
    velocity = figure.contact_function()(q, v)[1]
    rows = ca.vertcat(*[velocity[axis, figure.contacts.index(c)] for c, axis in force_layout(figure, points)])
    J = np.asarray(ca.Function("J", [v], [ca.jacobian(rows, v)])(np.zeros(figure.nv)))
    held = np.linalg.matrix_rank(J, tol=1e-9)
    chosen: list[int] = []
    for k in range(figure.nv):
        if np.linalg.matrix_rank(np.vstack([J, np.eye(figure.nv)[chosen + [k]]]), tol=1e-9) == held + len(chosen) + 1:
            chosen.append(k)
    return chosen


def hermite(s: Seams, shift: np.ndarray, duration: float, tau: np.ndarray) -> tuple[np.ndarray, ...]:
    """The cubic Hermite interpolation of the seams' q and v over the transition, at times tau (s)."""
    curve = CubicHermiteSpline([0.0, duration], np.stack([s.q_leave, s.q_enter + shift]),
                               np.stack([s.v_leave, s.v_enter]), axis=0)
    return curve(tau), curve(tau, 1), curve(tau, 2)


def crossfade(a: Clip, leave: float, b: Clip, enter: float, shift: np.ndarray, duration: float,
              tau: np.ndarray) -> tuple[np.ndarray, ...]:
    """A played on from `leave` blended linearly into B played up to `enter` (moved by `shift`)."""
    qa, va, aa = a.state(leave + tau)
    qb, vb, ab = b.state(enter - duration + tau)
    qb = qb + shift
    w, dw = (tau / duration)[:, None], 1.0 / duration
    return ((1 - w) * qa + w * qb, (1 - w) * va + w * vb + dw * (qb - qa),
            (1 - w) * aa + w * ab + 2 * dw * (vb - va))


@dataclass(frozen=True)
class Needs:
    """What a motion asks of the figure, per sample."""

    u: np.ndarray  # (N, nu) actuator controls
    force: np.ndarray  # (N, n_contacts, 3) ground forces at the contact points (world)
    base_force: np.ndarray  # (N,) |root force| no contact explains (N)
    base_moment: np.ndarray  # (N,) |root moment| no contact explains (N m)


def needs(model: Model, q: np.ndarray, v: np.ndarray, a: np.ndarray, contacts: list[list[str]]) -> Needs:
    """Inverse dynamics along a motion with the contact forces chosen per sample (module docstring)."""
    figure = Figure.of(model)
    nc = len(figure.contacts)
    qs, vs, as_, fs = (ca.SX.sym(n, k) for n, k in (("q", figure.nq), ("v", figure.nv), ("a", figure.nv),
                                                    ("f", 3 * nc)))
    tau = contact_inverse_dynamics(figure)(qs, vs, as_, fs)
    inverse = ca.Function("needs", [qs, vs, as_, fs], [ca.substitute(tau, fs, ca.DM.zeros(3 * nc)),
                                                     ca.jacobian(tau, fs)])
    B = figure.actuation
    actuated = np.any(B != 0, axis=1)
    pinv = np.linalg.pinv(B[actuated])
    root = [k for k in range(figure.nv) if not actuated[k]]
    translational = [k for k in root if figure.velocities[k].endswith(("_x", "_y", "_z"))]
    rotational = [k for k in root if k not in translational]
    n = q.shape[0]
    u, force = np.zeros((n, figure.nu)), np.zeros((n, nc, 3))
    base_force, base_moment = np.zeros(n), np.zeros(n)
    for i in range(n):
        tau0, G = (np.asarray(z) for z in inverse(q[i], v[i], a[i], np.zeros(3 * nc)))
        tau0 = tau0.ravel()
        cols = [3 * figure.contacts.index(c) + d for c in contacts[i] for d in range(3)
                if d < 2 or not figure.model.planar]
        f = np.zeros(3 * nc)
        if cols:
            A = np.vstack([BASE_WEIGHT * G[np.ix_(root, cols)], G[np.ix_(np.flatnonzero(actuated), cols)]])
            rhs = -np.concatenate([BASE_WEIGHT * tau0[root], tau0[actuated]])
            lower = np.array([0.0 if k % 3 == 1 else -np.inf for k in cols])
            f[cols] = lsq_linear(A, rhs, bounds=(lower, np.full(len(cols), np.inf)), method="bvls").x
        residual = tau0 + np.asarray(G) @ f
        u[i] = pinv @ residual[actuated]
        force[i] = f.reshape(nc, 3) if nc else force[i]
        base_force[i] = float(np.linalg.norm(residual[translational]))
        base_moment[i] = float(np.linalg.norm(residual[rotational]))
    return Needs(u, force, base_force, base_moment)


def touching(figure: Figure, q: np.ndarray, scheduled: list[list[str]]) -> list[list[str]]:
    """Per sample, the scheduled points that touch the ground there (below IN_CONTACT_M): an
    interpolated foot lifted off or sunk through the floor cannot push, which the transition's held
    feet always can."""
    h = np.stack([contact_heights(figure, x) for x in q]) if len(figure.contacts) else np.zeros((len(q), 0))
    return [[c for c in points if h[i, figure.contacts.index(c)] < IN_CONTACT_M] for i, points in enumerate(scheduled)]


def figures(prefix: str, n: Needs) -> dict[str, float]:
    """Torque RMS (over samples and actuators) and peak, unexplained base force and moment (RMS and peak)."""
    return {f"{prefix}_torque_rms_Nm": float(np.sqrt(np.mean(n.u**2))),
            f"{prefix}_torque_peak_Nm": float(np.max(np.abs(n.u), initial=0.0)),
            f"{prefix}_unexplained_base_force_rms_N": float(np.sqrt(np.mean(n.base_force**2))),
            f"{prefix}_unexplained_base_force_peak_N": float(np.max(n.base_force, initial=0.0)),
            f"{prefix}_unexplained_base_moment_rms_Nm": float(np.sqrt(np.mean(n.base_moment**2)))}


def solve_transition(model: Model, a: Clip, leave: float, b: Clip, enter: float, *, steps: int,
                     duration: float | None, min_duration: float | None = None, max_duration: float | None = None,
                     control_points: int | None = None, max_iterations: int = 500, report: ReportFn = no_report,
                     should_stop: StopFn = never_stop) -> tuple[Solution, Seams, dict[str, Solution]]:
    """The transition's solution, its seams, and every start's solution. The problem is not convex
    (a leg may swing forward or back): it is solved from both baselines and the better optimum kept."""
    s = seams(model, a, leave, b, enter)
    problem = declare(model, s, steps=steps, duration=duration, min_duration=min_duration, max_duration=max_duration)
    layout = default_layout(problem, None if control_points is None else
                            [min(control_points, p.steps + 3) for p in problem.phases])
    D = duration or 0.5 * (min_duration + max_duration)  # type: ignore[operator]
    shift, tau = guess_shift(model, s), np.linspace(0.0, D, 41)
    starts = {"crossfade": Guess(tau, crossfade(a, leave, b, enter, shift, D, tau)[0]),
              "hermite": Guess(tau, hermite(s, shift, D, tau)[0])}
    tries: dict[str, Solution] = {}
    for name, guess in starts.items():
        tries[name] = engine.solve(problem, transcription="bspline", layout=layout, guess=guess,
                                   max_iterations=max_iterations, report=report, should_stop=should_stop)
        if tries[name].result.status == "cancelled":
            break
    rank = {"succeeded": 0, "infeasible": 1}  # then a start that proved (local) infeasibility over one that ran out
    best = min(tries.values(), key=lambda z: (rank.get(z.result.status, 2), z.result.objective))
    return best, s, tries


def clip_shift(model: Model, s: Seams, b_end_q: np.ndarray) -> np.ndarray:
    """How far clip B moves: the free root coordinates' end value minus B's own."""
    shift = np.zeros(len(model.coordinate_names()))
    shift[s.free] = b_end_q[s.free] - s.q_enter[s.free]
    return shift


def guess_shift(model: Model, s: Seams) -> np.ndarray:
    """Before solving: B moved so its root starts where A's root is at the seam, plus A's drift."""
    shift = np.zeros(len(model.coordinate_names()))
    shift[s.free] = s.q_leave[s.free] - s.q_enter[s.free]
    return shift

"""Hierarchical refinement of a control-point solution (after Liu, Gortler & Cohen 1994).

Solve on few control points first; then, where the motion between collocation nodes still breaks
the equations of motion (the residual of inverse dynamics at every interval's midpoint, with the
torques and contact forces interpolated linearly between the nodes) or where the solve left a
constraint violated, split the span by inserting a knot, and solve again on the finer space. Knot
insertion keeps every curve of the coarse space (the finer space holds it exactly), so each level
starts from the last one's solution, mapped onto the new control points, with its multipliers: a
level's cost is never worse than the last one's, up to the solver's tolerance.

Knots stay on collocation nodes and a span never becomes shorter than one collocation interval:
the finest space is the default one, a span per interval.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from physanim.dynamics.figure import Figure
from physanim.progress import Progress, ReportFn, StopFn, never_stop, no_report
from physanim.spacetime.problem import Problem
from physanim.spacetime.solve import Solution, WarmStart, solve
from physanim.spacetime.terms import contact_inverse_dynamics
from physanim.spacetime.transcription import Guess, SplineLayout, structure_key


@dataclass(frozen=True)
class Level:
    """One solve of the hierarchy."""

    control_points: list[int]  # per phase
    variables: int
    objective: float
    status: str
    iterations: int
    wall_time_s: float
    residual: float  # the largest midpoint residual of the equations of motion (N m or N)
    split: int  # spans split for the next level


def midpoint_residuals(solution: Solution) -> list[np.ndarray]:
    """Per phase, per collocation interval: max |ID(q, v, a, f) - B u| at the interval's midpoint, q and its
    derivatives from the spline, u and the contact forces linear between the interval's nodes."""
    tr, figure = solution.transcribed, Figure.of(solution.problem.model)
    inverse = contact_inverse_dynamics(figure)
    points = solution.result.x[tr.q_index]  # (nq, all control points)
    out = []
    for i, (knots, phase) in enumerate(zip(tr.layout.phases, solution.problem.phases, strict=True)):
        mine = np.flatnonzero(solution.phase == i)
        c = points[:, tr.layout.offsets[i]: tr.layout.offsets[i] + knots.size].T  # (K, nq)
        s = (np.arange(phase.steps) + 0.5) / phase.steps
        T = solution.durations[i]
        q, qs, qss = (knots.basis(s, d) @ c for d in range(3))
        u = (solution.u[mine[:-1]] + solution.u[mine[1:]]) / 2
        f = (solution.force[mine[:-1]] + solution.force[mine[1:]]) / 2  # (steps, nc, 3)
        r = [np.max(np.abs(np.asarray(inverse(q[k], qs[k] / T, qss[k] / T**2, f[k].ravel())).ravel()
                           - figure.actuation @ u[k]), initial=0.0) for k in range(phase.steps)]
        out.append(np.asarray(r))
    return out


def finer_layout(solution: Solution, residuals: list[np.ndarray], tolerance: float) -> tuple[SplineLayout, int]:
    """The layout with a knot inserted in every span that holds an interval whose residual exceeds the
    tolerance, or a violated constraint's instant; at the node nearest the span's middle, never making a
    span shorter than one collocation interval. Returns it and the number of spans split."""
    layout, starts = solution.transcribed.layout, np.concatenate([[0.0], np.cumsum(solution.durations)])
    phases, split = [], 0
    for i, (knots, phase) in enumerate(zip(layout.phases, solution.problem.phases, strict=True)):
        bad = set(np.flatnonzero(residuals[i] > tolerance).tolist())
        for v in solution.violated:
            if v.time is not None and starts[i] <= v.time <= starts[i + 1] and solution.durations[i] > 0:
                bad.add(min(int((v.time - starts[i]) / solution.durations[i] * phase.steps), phase.steps - 1))
        ends = np.rint(knots.breakpoints * phase.steps).astype(int)  # spans in collocation intervals
        new = []
        for a, b in zip(ends[:-1], ends[1:], strict=True):
            if b - a >= 2 and any(a <= k < b for k in bad):
                new.append(((a + b) // 2) / phase.steps)
        split += len(new)
        phases.append(knots.insert(new))
    return SplineLayout(tuple(phases)), split


def carried_over(solution: Solution, problem: Problem, finer: SplineLayout) -> WarmStart:
    """The last level's solution as a warm start on the finer space: control points mapped by knot
    insertion (exact), every other variable and every multiplier of a row as it was (the rows do not
    depend on the control points); the bound multipliers of the control points start at zero."""
    tr, r = solution.transcribed, solution.result
    coarse = tr.layout
    blocks = tr.nlp.variables
    q_old = r.x[tr.q_index]  # (nq, K_old)
    q_new = np.concatenate([q_old[:, o: o + k.size] @ k.refinement(f).T
                            for k, f, o in zip(coarse.phases, finer.phases, coarse.offsets, strict=True)], axis=1)
    nq = q_old.shape[0]
    x = [q_new.T.ravel()]  # column-major storage of the (nq, K) block
    lam_x = [np.zeros(q_new.size)]
    for name, where in blocks.items():
        if name != "q":
            x.append(r.x[where])
            lam_x.append(r.lam_x[where])
    assert nq * sum(finer.sizes) == q_new.size
    return WarmStart(structure=structure_key(problem, "bspline", finer), transcription="bspline",
                     x=np.concatenate(x).tolist(), lam_x=np.concatenate(lam_x).tolist(), lam_g=r.lam_g.tolist())


def solve_refined(problem: Problem, *, control_points: list[int], levels: int, tolerance: float,
                  guess: Guess | None = None, max_iterations: int = 500, report: ReportFn = no_report,
                  should_stop: StopFn = never_stop) -> tuple[Solution, list[Level]]:
    """Solve level after level (at most `levels`), refining where the residual is above `tolerance`;
    stops early when nothing is left to split. Returns the last solution and every level's figures."""
    layout = SplineLayout.on_nodes(control_points, [p.steps for p in problem.phases])
    warm: WarmStart | None = None
    history: list[Level] = []
    solution: Solution | None = None
    for level in range(levels):
        prefix = f"level {level + 1} of {levels} ({sum(layout.sizes)} control points per coordinate)"

        def level_report(progress: Progress, prefix: str = prefix) -> None:
            report(replace(progress, message=f"{prefix}: {progress.message}" if progress.message else prefix))

        solution = solve(problem, transcription="bspline", layout=layout, guess=guess, warm_start=warm,
                         max_iterations=max_iterations, report=level_report, should_stop=should_stop)
        residuals = midpoint_residuals(solution)
        finer, split = finer_layout(solution, residuals, tolerance) if level + 1 < levels else (layout, 0)
        r = solution.result
        history.append(Level(control_points=layout.sizes, variables=int(r.x.size), objective=float(r.objective),
                             status=r.status, iterations=r.iterations, wall_time_s=r.wall_time_s,
                             residual=float(max((np.max(z, initial=0.0) for z in residuals), default=0.0)),
                             split=split))
        if split == 0 or r.status == "cancelled" or should_stop():
            break
        warm, layout = carried_over(solution, problem, finer), finer
    assert solution is not None
    return solution, history


__all__ = ["Level", "carried_over", "finer_layout", "midpoint_residuals", "solve_refined"]

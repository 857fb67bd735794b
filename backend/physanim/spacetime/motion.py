"""A solved spacetime problem as the Motion every task returns.

Samples are the transcription's nodes, each time once (Hermite-Simpson's knots and midpoints; a
phase boundary shows the phase that starts there). Forces are the actuator controls by actuator
name and the ground force on each contact point (`contact:heel:normal`, `contact:heel:tangent_x`, N).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from physanim.dynamics.figure import Figure
from physanim.models.geometry import BodyDisplay
from physanim.motion.build import articulated_motion, contact_series
from physanim.motion.document import ControlPoints, Handle, Motion, SolverReport
from physanim.spacetime.solve import Solution
from physanim.spacetime.validity import dynamics_residual


def solution_motion(solution: Solution, *, kind: str, handles: list[Handle] | None = None,
                    validity: Mapping[str, float] | None = None,
                    extra_bodies: Mapping[str, tuple[BodyDisplay, Sequence[float]]] | None = None) -> Motion:
    """The Motion of a solution; extra_bodies: static scene objects {name: (display, [x, y, z])}."""
    figure = Figure.of(solution.problem.scaled_model())
    keep = solution.unique()
    t, q, u, force = solution.t[keep], solution.q[keep], solution.u[keep], solution.force[keep]
    forces = {name: u[:, k] for k, name in enumerate(figure.actuators)}
    forces |= contact_series(figure.contacts, force, figure.planar)
    r = solution.result
    report = SolverReport(name=r.solver, status=r.status, return_status=r.return_status, iterations=r.iterations,
                          objective=r.objective, constraint_violation=r.constraint_violation,
                          wall_time_s=r.wall_time_s, setup_s=r.setup_s)
    figures = {"dynamics_residual_Nm": dynamics_residual(solution), **(validity or {})}
    motion = articulated_motion(kind, figure, t, q, forces, report, figures, handles=handles,
                                violated=solution.violated, solver_state=solution.solver_state(),
                                extra_bodies=extra_bodies)
    motion.control_points = control_points(solution, figure)
    return motion


def control_points(solution: Solution, figure: Figure) -> ControlPoints | None:
    """A control-point solution's control points, each at its Greville abscissa in the motion's time."""
    layout = solution.transcribed.layout
    if layout is None:
        return None
    starts = np.concatenate([[0.0], np.cumsum(solution.durations)])
    times = np.concatenate([starts[i] + d * k.greville() for i, (k, d) in enumerate(zip(layout.phases,
                                                                                          solution.durations,
                                                                                          strict=True))])
    values = solution.result.x[solution.transcribed.q_index]  # (nq, control points)
    return ControlPoints(times=times.tolist(), phase=np.repeat(np.arange(len(layout.phases)), layout.sizes).tolist(),
                         coordinates={name: values[k].tolist() for k, name in enumerate(figure.coordinates)})

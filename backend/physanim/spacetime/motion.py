"""A solved spacetime problem as the Motion every task returns.

Samples are the transcription's nodes, each time once (Hermite-Simpson's knots and midpoints; a
phase boundary shows the phase that starts there). Forces are the actuator controls by actuator
name and the ground force on each contact point (`contact:heel:normal`, `contact:heel:tangent_x`, N).
"""

from __future__ import annotations

import numpy as np

from physanim.dynamics import body_poses
from physanim.models.geometry import BodyDisplay, DisplayModel
from physanim.motion import BodyTrack, Handle, Motion, SolverReport, contact_series
from physanim.spacetime.solve import Solution
from physanim.spacetime.validity import dynamics_residual


def solution_motion(solution: Solution, *, kind: str, handles: list[Handle] | None = None,
                    validity: dict[str, float] | None = None, extra_bodies: dict[str, tuple[BodyDisplay, list[float]]]
                    | None = None) -> Motion:
    """The Motion of a solution; extra_bodies: static scene objects {name: (display, [x, y, z])}."""
    model = solution.problem.model
    keep = solution.unique()
    t, q, u, force = solution.t[keep], solution.q[keep], solution.u[keep], solution.force[keep]
    poses = body_poses(model, q)
    bodies = {name: BodyTrack(position=p.tolist(), quaternion=quat.tolist()) for name, (p, quat) in poses.items()}
    display = model.display()
    for name, (shape, position) in (extra_bodies or {}).items():
        display.bodies.append(shape)
        bodies[name] = BodyTrack(position=[list(position)] * t.size, quaternion=[[1.0, 0.0, 0.0, 0.0]] * t.size)
    forces: dict[str, list[float]] = {a.name: u[:, k].tolist() for k, a in enumerate(model.actuators)}
    contacts = [c.name for b in model.bodies for c in b.contacts]
    forces |= {name: f.tolist() for name, f in contact_series(contacts, force, model.planar).items()}
    r = solution.result
    figures = {"dynamics_residual_Nm": dynamics_residual(solution)}
    figures.update(validity or {})
    return Motion(
        kind=kind,
        times=t.tolist(),
        coordinates={name: q[:, j].tolist() for j, name in enumerate(model.coordinate_names())},
        forces=forces,
        bodies=bodies,
        model=DisplayModel(name=display.name, bodies=display.bodies),
        solver=SolverReport(name=r.solver, status=r.status, return_status=r.return_status, iterations=r.iterations,
                            objective=r.objective, constraint_violation=r.constraint_violation,
                            wall_time_s=r.wall_time_s, setup_s=r.setup_s),
        validity={k: float(v) for k, v in figures.items() if v is not None and np.isfinite(v)},
        handles=handles or [],
        violated_constraints=solution.violated,
        solver_state=solution.solver_state(),
    )

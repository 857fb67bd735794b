"""The one builder of an articulated figure's Motion, and the names and samples every Motion shares.

Whatever made the motion (a simulation, a closed loop, a control graph, a spacetime solve, inverse
dynamics), its Motion is built here: coordinates by name, forces by name (actuator torques, the
contact forces as `contact:<point>:normal|tangent_x|tangent_z`, any extra series), the world pose of
every body from the figure's kinematics, the display model, the solver's report and the validity
figures. The page plays any Motion the same way.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from physanim.dynamics.api import body_poses
from physanim.dynamics.figure import Figure
from physanim.models.geometry import BodyDisplay
from physanim.motion.document import BodyTrack, Ghost, GraphTrace, Handle, Motion, SolverReport, ViolatedConstraint

MAX_RECORDED_SAMPLES = 2001  # what a Motion carries by default: enough to play and plot, small enough to send
FRAME_RATE_HZ = 100.0  # display samples per second of a closed loop; its simulation step is much finer


def recorded(n_steps: int, every: int | None) -> np.ndarray:
    """Indices of the samples a Motion keeps out of n_steps + 1: every k-th, and always the last."""
    k = every or max(1, -(-n_steps // (MAX_RECORDED_SAMPLES - 1)))
    return np.unique(np.r_[np.arange(0, n_steps + 1, k), n_steps])


def frames(n_samples: int, dt: float, rate_hz: float = FRAME_RATE_HZ) -> np.ndarray:
    """Indices of the samples shown at a display rate: every k-th and always the last."""
    k = max(1, int(round(1.0 / (rate_hz * dt))))
    idx = np.arange(0, n_samples, k)
    return idx if idx[-1] == n_samples - 1 else np.append(idx, n_samples - 1)


def contact_series(names: Sequence[str], forces: np.ndarray, planar: bool) -> dict[str, np.ndarray]:
    """The Motion's names for contact forces (N, n_contacts, 3), the ground's force on each point in the
    world frame (y up): `contact:<point>:normal` (y), `contact:<point>:tangent_x` and, in 3D, `:tangent_z`."""
    out: dict[str, np.ndarray] = {}
    for k, name in enumerate(names):
        out[f"contact:{name}:normal"] = forces[:, k, 1]
        out[f"contact:{name}:tangent_x"] = forces[:, k, 0]
        if not planar:
            out[f"contact:{name}:tangent_z"] = forces[:, k, 2]
    return out


def step_report(name: str, status: str, steps: int, wall_time_s: float, message: str) -> SolverReport:
    """The solver report of a time-stepping computation: iterations are steps."""
    return SolverReport(name=name, status=status, return_status=message, iterations=steps, objective=None,
                        constraint_violation=None, wall_time_s=wall_time_s)


def articulated_motion(kind: str, figure: Figure, times: np.ndarray, q: np.ndarray,
                       forces: Mapping[str, np.ndarray], solver: SolverReport,
                       validity: Mapping[str, float] | None = None, *, handles: list[Handle] | None = None,
                       violated: list[ViolatedConstraint] | None = None, graph: GraphTrace | None = None,
                       solver_state: dict[str, Any] | None = None,
                       extra_bodies: Mapping[str, tuple[BodyDisplay, Sequence[float]]] | None = None) -> Motion:
    """The Motion of a figure: coordinates q (N, nq) at `times`, forces by name, world poses of every body.
    extra_bodies: static scene objects {name: (display, [x, y, z])} (an obstacle). Non-finite validity
    figures are left out (JSON has no NaN)."""
    n = len(times)
    poses = body_poses(figure, q) if n else {b: (np.zeros((0, 3)), np.zeros((0, 4))) for b in figure.bodies}
    bodies = {name: BodyTrack(position=p.tolist(), quaternion=quat.tolist()) for name, (p, quat) in poses.items()}
    display = figure.model.display()
    for name, (shape, position) in (extra_bodies or {}).items():
        display.bodies.append(shape)
        bodies[name] = BodyTrack(position=[list(position)] * n, quaternion=[[1.0, 0.0, 0.0, 0.0]] * n)
    return Motion(
        kind=kind,
        times=np.asarray(times, dtype=float).tolist(),
        coordinates={name: q[:, k].tolist() for k, name in enumerate(figure.coordinates)},
        forces={name: np.asarray(series, dtype=float).tolist() for name, series in forces.items()},
        bodies=bodies,
        model=display,
        solver=solver,
        validity={k: float(v) for k, v in (validity or {}).items() if v is not None and np.isfinite(v)},
        handles=handles or [],
        violated_constraints=violated or [],
        graph=graph,
        solver_state=solver_state,
    )


def figure_ghost(name: str, label: str, figure: Figure, q: np.ndarray) -> Ghost:
    """The figure at configurations q (one row per sample of the Motion), as a ghost drawn beside it."""
    poses = body_poses(figure, q)
    return Ghost(name=name, label=label, coordinates={c: q[:, k].tolist() for k, c in enumerate(figure.coordinates)},
                 bodies={b: BodyTrack(position=p.tolist(), quaternion=r.tolist()) for b, (p, r) in poses.items()})

"""From a closed-loop rollout to the Motion the page plays: frames at a display rate, names for everything."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from physanim.control.closed_loop import ClosedLoop
from physanim.dynamics.api import body_poses
from physanim.models.geometry import DisplayModel
from physanim.models.schema import Model
from physanim.motion import BodyTrack, Handle, Motion, SolverReport

FRAME_RATE_HZ = 100.0  # display samples per second; the simulation's own step is much finer


def full_trajectory(loop: ClosedLoop, z0: np.ndarray, W: np.ndarray, Z: np.ndarray, Y: np.ndarray,
                    w_end: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """times (N+1,), states (N+1, nz), outputs (N+1, ny): the rollout with its start, and the outputs at its end
    (from w_end, the inputs at t = N dt; by default the last step's, which suits loops without references)."""
    n = W.shape[0]
    states = np.vstack([z0, Z])
    last = W[-1].copy() if w_end is None else np.asarray(w_end, dtype=float)
    last[0] = n * loop.dt
    outputs = np.vstack([Y, loop.output_at(n * loop.dt, Z[-1], last)[None]]) if loop.ny else np.zeros((n + 1, 0))
    return np.arange(n + 1) * loop.dt, states, outputs


def frames(n_samples: int, dt: float, rate_hz: float = FRAME_RATE_HZ) -> np.ndarray:
    """Indices of the samples shown: every k-th (k from the display rate) and always the last."""
    k = max(1, int(round(1.0 / (rate_hz * dt))))
    idx = np.arange(0, n_samples, k)
    return idx if idx[-1] == n_samples - 1 else np.append(idx, n_samples - 1)


def motion_from_rollout(*, kind: str, model: Model, display: DisplayModel | None = None, times: np.ndarray,
                        states: np.ndarray, outputs: np.ndarray, loop: ClosedLoop, solver: SolverReport,
                        series: Mapping[str, np.ndarray] | None = None, validity: Mapping[str, float] | None = None,
                        handles: list[Handle] | None = None, solver_state: dict[str, Any] | None = None) -> Motion:
    """The Motion of a rollout: coordinates, applied torques (plus `series`, e.g. tracking errors, shown
    beside them in the plots), body poses, at FRAME_RATE_HZ."""
    idx = frames(len(times), loop.dt)
    q = states[idx, :model.nq]
    torque = outputs[idx, slice(*loop.y_layout()["torque"])]
    forces = {a.name: torque[:, k].tolist() for k, a in enumerate(model.actuators)}
    for name, values in (series or {}).items():
        forces[name] = np.asarray(values)[idx].tolist()
    poses = body_poses(model, q)
    return Motion(
        kind=kind, times=times[idx].tolist(),
        coordinates={name: q[:, k].tolist() for k, name in enumerate(model.coordinate_names())},
        forces=forces,
        bodies={name: BodyTrack(position=p.tolist(), quaternion=r.tolist()) for name, (p, r) in poses.items()},
        model=display or model.display(), solver=solver, validity=dict(validity or {}), handles=handles or [],
        solver_state=solver_state)

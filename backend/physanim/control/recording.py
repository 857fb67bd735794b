"""From a closed-loop rollout to the Motion the page plays: frames at a display rate, names for everything."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from physanim.control.closed_loop import ClosedLoop
from physanim.control.creatures import Fluid, GaitLoop, OscillatorSpec
from physanim.control.objectives import Layout, ObjectiveTerm, evaluate_terms, term_values
from physanim.control.skills import SETTLE_S
from physanim.dynamics.figure import Figure
from physanim.motion.build import articulated_motion, frames
from physanim.motion.document import Handle, Motion, SolverReport
from physanim.simulation import Run

RECORDED = ["torque", "com", "heading"]  # what an articulated run offers the objectives


def articulated_recording(figure: Figure, dt: float, run: Run, controls: slice,
                          com: bool) -> tuple[Layout, np.ndarray, np.ndarray]:
    """A planar figure's run (a control graph's, a network's) as the objectives read it: (layout, Y, Z), Y with
    the applied torques (the run's `controls` outputs times each drive's gear), the centre of mass (only when
    a term needs it: zeros otherwise) and the heading (0: a planar figure faces +x)."""
    nq, nv, nu, n = figure.nq, figure.nv, figure.nu, run.steps
    Z = run.x[1:n + 1]
    torque = run.y[:n, controls] * np.array([d.gear for d in figure.drives])
    if com:
        X = run.x[:n]
        position = np.array(figure.com_function().map(n)(X[:, :nq].T, X[:, nq:nq + nv].T)[0]).T
    else:
        position = np.zeros((n, 3))
    Y = np.hstack([torque, position, np.zeros((n, 1))])
    layout = Layout(dt=dt, y={"torque": (0, nu), "com": (nu, nu + 3), "heading": (nu + 3, nu + 4)},
                    coordinates={name: k for k, name in enumerate(figure.coordinates)})
    return layout, Y, Z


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


def motion_from_rollout(*, kind: str, loop: ClosedLoop, times: np.ndarray, states: np.ndarray, outputs: np.ndarray,
                        solver: SolverReport, series: Mapping[str, np.ndarray] | None = None,
                        validity: Mapping[str, float] | None = None, handles: list[Handle] | None = None,
                        solver_state: dict[str, Any] | None = None) -> Motion:
    """The Motion of a rollout: coordinates, applied torques (plus `series`, e.g. tracking errors, shown
    beside them in the plots), body poses, at the display rate."""
    figure = loop.plant.figure
    idx = frames(len(times), loop.dt)
    torque = outputs[idx, loop.step.y["torque"]]
    forces = {name: torque[:, k] for k, name in enumerate(figure.actuators)}
    forces |= {name: np.asarray(values)[idx] for name, values in (series or {}).items()}
    return articulated_motion(kind, figure, times[idx], states[idx, :figure.nq], forces, solver, validity,
                              handles=handles, solver_state=solver_state)


def gait_motion(gait: GaitLoop, best: OscillatorSpec, *, fluid: Fluid, duration: float, terms: list[ObjectiveTerm],
                solver: SolverReport, initial: float, solver_state: dict[str, Any]) -> Motion:
    """The gait rolled out once more and recorded; the validity figures compare its objective with the start's."""
    loop = gait.loop
    n = int(round(duration / loop.dt))
    W = gait.inputs(n, gait.parameters(best, fluid))
    z0 = gait.initial_state()
    Z, Y = loop.rollout(z0, W)
    times, states, outputs = full_trajectory(loop, z0, W, Z, Y)
    layout = gait.layout()
    com = outputs[:, slice(*layout.y["com"])]
    heading = outputs[:, slice(*layout.y["heading"])][:, 0]
    first = int(round(min(SETTLE_S, duration / 2) / loop.dt))
    validity = {"objective": evaluate_terms(terms, layout, Y, Z), "initial_objective": initial,
                "distance_m": float(np.linalg.norm(com[-1, :2] - com[first, :2])),
                "mean_speed_m_s": float(np.linalg.norm(com[-1, :2] - com[first, :2]) / max(times[-1] - times[first],
                                                                                            1e-9)),
                **{f"term_{k}": v for k, v in term_values(terms, layout, Y, Z).items()}}
    return motion_from_rollout(kind="tune", loop=loop, times=times, states=states, outputs=outputs, solver=solver,
                               series={"heading": heading}, validity=validity, solver_state=solver_state)

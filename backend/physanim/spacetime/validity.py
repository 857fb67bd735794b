"""How physical an optimized motion is, checked against the continuous dynamics.

- `dynamics_residual`: the largest residual of the equations of motion at the transcription's
  nodes (N m or N), i.e. how well the solver met them;
- `resimulate`: the motion's own torques fed to `dynamics.simulate` on a finer step, from the
  optimized start. Contact phases cannot be replayed with the optimizer's rigid, scheduled
  contact, so the whole motion runs on the simulator's own ground (the model's spring-damper
  with smoothed Coulomb friction, which has no static friction): an honest but strict test.
  `resimulate_phase` replays one phase alone from the optimized state at its start (a flight
  without contact: only the torques and gravity act, so the result tests the dynamics and the
  transcription and nothing else).
"""

from __future__ import annotations

import numpy as np

from physanim.models.schema import Model
from physanim.simulation import Trajectory, open_loop_rollout, plant_of, simulate
from physanim.spacetime.solve import Solution


def dynamics_residual(solution: Solution) -> float:
    values = solution.block("dynamics")
    return float(np.max(np.abs(values), initial=0.0))


def controls_at(solution: Solution, times: np.ndarray) -> np.ndarray:
    """The optimized torques at these times (N, nu), as the transcription defines them between its
    nodes: linear between finite-difference knots, the quadratic through knot, midpoint and knot
    in Hermite-Simpson. A time on a phase boundary belongs to the phase that starts there."""
    times = np.asarray(times, dtype=float)
    out = np.zeros((times.size, solution.u.shape[1]))
    starts = np.concatenate([[0.0], np.cumsum(solution.durations)])
    last = len(starts) - 2
    quadratic = solution.transcribed.method == "hermite_simpson"
    for i in range(last + 1):
        inside = (times >= starts[i]) & ((times < starts[i + 1]) | (i == last))
        if not np.any(inside):
            continue
        mine = solution.phase == i
        t, u = solution.t[mine], solution.u[mine]
        tq = np.clip(times[inside], t[0], t[-1])
        if not quadratic:
            out[inside] = np.stack([np.interp(tq, t, u[:, k]) for k in range(u.shape[1])], axis=1)
            continue
        j = np.clip(np.searchsorted(t[::2], tq, side="right") - 1, 0, (t.size - 1) // 2 - 1) * 2
        t0, tm, t1, s = t[j, None], t[j + 1, None], t[j + 2, None], tq[:, None]
        out[inside] = (u[j] * (s - tm) * (s - t1) / ((t0 - tm) * (t0 - t1))
                       + u[j + 1] * (s - t0) * (s - t1) / ((tm - t0) * (tm - t1))
                       + u[j + 2] * (s - t0) * (s - tm) / ((t1 - t0) * (t1 - tm)))
    return out


def grid_step(t: np.ndarray) -> float:
    """The smallest step of the time grid. Where two phases meet, their shared boundary sample may
    differ by rounding (1e-17 s): such gaps are not steps and would ask for 1e16 fine steps."""
    steps = np.diff(t)
    return float(np.min(steps[steps > 1e-9 * max(float(t[-1] - t[0]), 1e-12)]))


def _fine_controls(solution: Solution, start: float, duration: float, dt: float) -> tuple[np.ndarray, int]:
    n = max(1, int(round(duration / dt)))
    midpoints = start + (np.arange(n) + 0.5) * dt  # zero-order hold with each step's middle value
    return controls_at(solution, midpoints), n


def prepare_resimulation(model: Model) -> None:
    """Build the compiled rollouts `resimulate` and `resimulate_phase` run (with the ground and without), so
    that the process jobs fork from holds them and a job's validity check builds nothing."""
    for contact in (True, False):
        open_loop_rollout(plant_of(model, contact=contact))


def _replayed(solution: Solution) -> tuple[Model, bool]:
    """The figure a replay simulates (the model with its mass factors), and whether to compile its rollout: a
    model with factors other than 1 is usually met once (a slider's value), and compiling its rollouts costs
    about 0.6 s of gcc where the interpreted replay of a jump takes 0.05 s."""
    problem = solution.problem
    return problem.scaled_model(), all(s == 1.0 for s in problem.mass_scales.values())


def resimulate(solution: Solution, *, refine: int = 10, contact: bool = True) -> Trajectory:
    """The whole motion re-simulated with its torques on a `refine` times finer step, from its start."""
    model, compiled = _replayed(solution)
    dt = grid_step(solution.t) / refine
    duration = float(solution.t[-1] - solution.t[0])
    controls, n = _fine_controls(solution, float(solution.t[0]), duration, dt)
    return simulate(model, duration=n * dt, dt=dt, q0=solution.q[0], v0=solution.v[0], controls=controls,
                    contact=contact, compiled=compiled)


def resimulate_phase(solution: Solution, phase: int, *, refine: int = 10) -> tuple[Trajectory, np.ndarray]:
    """A flight re-simulated without ground contact from the optimized state where the ground stops
    acting (the phase's first node; with finite differences, whose boundary knot still carries the
    stance's force, the first knot after it), to the phase's end; returns the trajectory and the
    optimized q at that end (to compare with)."""
    model, compiled = _replayed(solution)
    starts = np.concatenate([[0.0], np.cumsum(solution.durations)])
    mine = np.flatnonzero(solution.phase == phase)
    free = mine[np.all(solution.force[mine] == 0.0, axis=(1, 2))]
    t0, t1 = float(solution.t[free[0]]), float(starts[phase + 1])
    i0, i1 = int(free[0]), int(np.argmin(np.abs(solution.t - t1)))  # the state at the phase's end
    dt = grid_step(solution.t) / refine
    controls, n = _fine_controls(solution, t0, t1 - t0, dt)
    trajectory = simulate(model, duration=n * dt, dt=dt, q0=solution.q[i0], v0=solution.v[i0], controls=controls,
                          contact=False, compiled=compiled)
    return trajectory, solution.q[i1]

"""Forward dynamics: a figure, an initial state and actuator controls over time in; its motion out.

The model's own equations, M(q) v' + C(q, v) v + g(q) = tau_actuators + tau_passive + J^T f_ground,
integrated with classical RK4 or semi-implicit Euler on a fixed step by the compiled rollout of
dynamics.simulate. Controls are samples per actuator, interpolated piecewise linearly; each step
holds the value at its midpoint (a zero-order hold that is second-order accurate in the step).
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from physanim import dynamics as D
from physanim.dynamics import functions as fn
from physanim.models import GroundContact, Model
from physanim.motion import Motion, contact_series
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks._dynamics_common import (
    ModelRef,
    Samples,
    articulated_motion,
    check_names,
    checked_initial_state,
    configuration,
    recorded,
    step_report,
    velocity,
)
from physanim.tasks._rollout import cached_rollout, run_rollout
from physanim.tasks.base import DurationLimit, SpecBase, dt_within_step_limit, step_count

StateGiven = dict[str, float] | list[float] | None


class SimulateSpec(SpecBase):
    """Simulate a figure from an initial state under actuator controls over time (or none)."""

    kind: Literal["simulate"]
    model: ModelRef = Field(default="double_pendulum", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline")
    q0: StateGiven = Field(default=None, description="initial coordinates (m, rad; quaternions [w, x, y, z]): "
                           "a mapping coordinate name -> value (others neutral) or one value per coordinate; "
                           "default the neutral configuration")
    v0: StateGiven = Field(default=None, description="initial velocities (m/s, rad/s): a mapping velocity name -> "
                           "value (others zero) or one value per velocity; default at rest")
    duration: DurationLimit = Field(default=2.0, gt=0, description="simulated time (s)")
    dt: float = Field(default=0.001, gt=0, le=0.1, description="time step (s)")
    integrator: Literal["rk4", "euler"] = Field(default="rk4", description="classical RK4 or semi-implicit Euler")
    contact: bool = Field(default=True, description="the ground plane y = 0 pushes on the model's contact points")
    ground: GroundContact | None = Field(default=None, description="ground stiffness, damping and friction; "
                                         "default the model's own")
    controls: Samples | None = Field(default=None, description="actuator controls over time: times (s) and "
                                     "values per actuator name (N m or N, before the gear); none: unactuated")
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

    _initial_state = field_validator("q0", "v0")(checked_initial_state)

    _steps_within_limit = field_validator("dt")(dt_within_step_limit)

    @field_validator("controls")
    @classmethod
    def _known_actuators(cls, controls: Samples | None, info: ValidationInfo) -> Samples | None:
        if controls is not None and (model := info.data.get("model")) is not None:
            check_names(controls.values, [a.name for a in model.actuators], "an actuator")
        return controls


def actuator_forces(model: Model, controls: np.ndarray) -> np.ndarray:
    """Each actuator's generalized force gear * clip(u, lower, upper) (N m or N), for rows of controls."""
    lower = np.array([a.lower for a in model.actuators])
    upper = np.array([a.upper for a in model.actuators])
    gear = np.array([a.gear for a in model.actuators])
    return gear * np.clip(controls, lower, upper)


def energy_validity(model: Model, q: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float) -> dict[str, float]:
    """Energy drift of a passive figure or, with actuators or dampers at work, the error of the energy
    balance E(t) - E(0) = their work (trapezoidal rule on the steps); for motions without ground contact.

    tau (n, nv): actuator forces held over each step. Relative figures divide by the largest kinetic
    energy, potential-energy change or work along the motion.
    """
    art = D.articulation(model)
    kinetic, potential = (np.array(e).ravel() for e in fn.energy_function(art).map(len(q))(q.T, v.T))
    energy = kinetic + potential
    damping = np.array(art.damping)
    power_damping = -0.5 * (damping * v[1:] ** 2 + damping * v[:-1] ** 2).sum(axis=1)
    step_work = dt * ((tau * 0.5 * (v[1:] + v[:-1])).sum(axis=1) + power_damping)
    work = np.r_[0.0, np.cumsum(step_work)]
    error = float(np.max(np.abs(energy - energy[0] - work)))
    scale = max(float(kinetic.max()), float(np.ptp(potential)), float(np.abs(work).max()), 1e-12)
    name = "energy_drift" if not np.any(tau) and not np.any(damping) else "energy_balance_error"
    return {f"{name}_J": error, f"{name}_relative": error / scale}


def solve(spec: SimulateSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: dict[str, Any] | None = None) -> Motion:
    """Integrate; the Motion carries the coordinates, actuator forces, contact forces and energy figures."""
    started = time.perf_counter()
    model, dt = spec.model, spec.dt
    n = step_count(spec.duration, dt)
    art = D.articulation(model)
    ground = (spec.ground or model.ground) if spec.contact else None
    contacts = [c.name for c in art.contacts] if ground is not None else []
    names = [a.name for a in model.actuators]
    step_times = np.arange(n) * dt
    controls = spec.controls.at(names, step_times + dt / 2) if spec.controls else np.zeros((n, model.nu))
    key = ("simulate", art.key, float(dt), spec.integrator, ground.model_dump_json() if ground else None)
    rollout = cached_rollout(key, lambda: D.step_function(model, dt=dt, integrator=spec.integrator,
                                                          contact=ground is not None, ground=ground))
    x0 = np.concatenate([configuration(model, spec.q0), velocity(model, spec.v0)])
    run = run_rollout(rollout, x0, controls, t0=0.0, dt=dt, report=report, should_stop=should_stop)
    steps = len(run.x) - 1
    q, v = run.x[:, :model.nq], run.x[:, model.nq:]
    times = np.arange(steps + 1) * dt

    forces = np.zeros((steps + 1, len(contacts), 3))
    validity: dict[str, float] = {}
    if contacts:
        forces[:steps] = run.contact_force
        forces[steps] = np.array(fn.ground_force_function(art, ground)(q[-1], v[-1])).T
        heights = np.array(fn.contact_function(art).map(steps + 1)(q.T, v.T)[0])[1]
        validity["max_penetration_m"] = float(max(0.0, -heights.min()))
    if steps and not np.any(forces):  # the ground's force switches on at touchdown: no energy figure with it
        tau_steps = np.zeros((steps, model.nv))
        for j, drive in enumerate(art.drives):
            tau_steps[:, drive.v_index] += actuator_forces(model, controls[:steps])[:, j]
        validity |= energy_validity(model, q, v, tau_steps, dt)

    keep = recorded(steps, spec.output_every)
    applied = actuator_forces(model, spec.controls.at(names, times[keep]) if spec.controls
                              else np.zeros((len(keep), model.nu)))
    series = {name: applied[:, j] for j, name in enumerate(names)}
    series |= contact_series(contacts, forces[keep], model.planar)
    solver = step_report(spec.integrator, run.status, steps, time.perf_counter() - started, run.message)
    return articulated_motion("simulate", model, times[keep], q[keep], series, solver, validity)


Spec = SimulateSpec

"""Forward dynamics: a figure, an initial state and actuator controls over time in; its motion out.

The model's own equations, M(q) v' + C(q, v) v + g(q) = tau_actuators + tau_passive + J^T f_ground,
integrated with classical RK4 or semi-implicit Euler on a fixed step (simulation.simulate).
Controls are samples per actuator, interpolated piecewise linearly; each step holds the value at
its midpoint (a zero-order hold that is second-order accurate in the step).
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from physanim.dynamics import Figure
from physanim.limits import (
    DurationLimit,
    dt_within_step_limit,
    step_count,
)
from physanim.models import GroundContact
from physanim.models.checks import FieldErrors
from physanim.models.fields import (
    COORDINATES,
    VELOCITIES,
    ModelRef,
    StateGiven,
    check_names,
    checked_initial_state,
    configuration,
    time_series,
    velocity,
)
from physanim.motion.build import articulated_motion, contact_series, recorded, step_report
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.simulation import simulate
from physanim.simulation.validity import (
    blown_up,
    contact_energy_validity,
    energy_validity,
    inside_floor,
    max_penetration,
)
from physanim.tasks.base import Solved, SpecBase, TaskKind, with_examples
from physanim.tasks.fields import Samples, check_result_size


class SimulateSpec(SpecBase):
    """Simulate a figure from an initial state under actuator controls over time (or none)."""

    model_config = with_examples({"kind": "simulate", "model": "double_pendulum", "q0": [1.2, -0.6],
                                  "v0": [0.0, 1.0], "duration": 5.0})

    kind: Literal["simulate"]
    model: ModelRef = Field(default="double_pendulum", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline")
    q0: StateGiven = Field(default=None, json_schema_extra=COORDINATES,
                           description="initial coordinates (m, rad; quaternions [w, x, y, z]): "
                           "a mapping coordinate name -> value (others neutral) or one value per coordinate; "
                           "default the neutral configuration")
    v0: StateGiven = Field(default=None, json_schema_extra=VELOCITIES,
                           description="initial velocities (m/s, rad/s): a mapping velocity name -> "
                           "value (others zero) or one value per velocity; default at rest")
    duration: DurationLimit = Field(default=2.0, gt=0, description="simulated time (s)")
    dt: float = Field(default=0.001, gt=0, le=0.1, description="time step (s)")
    integrator: Literal["rk4", "euler"] = Field(default="rk4", description="classical RK4 or semi-implicit Euler")
    contact: bool = Field(default=True, description="the ground plane y = 0 pushes on the model's contact points")
    ground: GroundContact | None = Field(default=None, description="ground stiffness, damping and friction; "
                                         "default the model's own")
    controls: Samples | None = Field(default=None, json_schema_extra=time_series("samples", motion="forces"),
                                     description="actuator controls over time: times (s) and "
                                     "values per actuator name (N m or N, before the gear); none: unactuated")
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

    _initial_state = field_validator("q0", "v0")(checked_initial_state)

    _steps_within_limit = field_validator("dt")(dt_within_step_limit)

    @model_validator(mode="after")
    def _result_fits(self) -> SimulateSpec:
        check_result_size("SimulateSpec", step_count(self.duration, self.dt), self.output_every, self.model)
        return self

    @model_validator(mode="after")
    def _on_the_floor(self) -> SimulateSpec:
        said = inside_floor(Figure.of(self.model), configuration(self.model, self.q0)) if self.contact else None
        if said is not None:
            errors = FieldErrors()
            errors.add(("q0",), self.q0, "inside_floor", said)
            errors.raise_if_any("SimulateSpec")
        return self

    @field_validator("controls")
    @classmethod
    def _known_actuators(cls, controls: Samples | None, info: ValidationInfo) -> Samples | None:
        if controls is not None and (model := info.data.get("model")) is not None:
            check_names(controls.values, [a.name for a in model.actuators], "an actuator")
        return controls


def solve(spec: SimulateSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    """Integrate; the Motion carries the coordinates, actuator forces, contact forces and energy figures."""
    started = time.perf_counter()
    figure, dt = Figure.of(spec.model), spec.dt
    n = step_count(spec.duration, dt)
    controls = spec.controls.at(figure.actuators, np.arange(n) * dt + dt / 2) if spec.controls else \
        np.zeros((n, figure.nu))
    run = simulate(figure, duration=n * dt, dt=dt, q0=configuration(spec.model, spec.q0),
                   v0=velocity(spec.model, spec.v0), controls=controls, integrator=spec.integrator,
                   contact=spec.contact, ground=spec.ground, report=report, should_stop=should_stop)
    validity: dict[str, float] = {}
    if run.contact_names:
        validity["max_penetration_m"] = max_penetration(figure, run.q)
    tau = figure.generalized_forces(controls[:run.steps])
    if run.steps and not np.any(run.contact_forces):  # the ground switches on at touchdown: no energy figure then
        validity |= energy_validity(figure, run.q, run.v, tau, dt)
    elif run.steps:  # on the ground: the energy it gained beyond the work put in (a blow-up gains without bound)
        validity |= contact_energy_validity(figure, run.q, run.v, tau, dt, spec.ground or spec.model.ground)
    keep = recorded(run.steps, spec.output_every)
    applied = figure.actuator_forces(spec.controls.at(figure.actuators, run.times[keep]) if spec.controls
                                     else np.zeros((len(keep), figure.nu)))
    series = {name: applied[:, j] for j, name in enumerate(figure.actuators)}
    series |= contact_series(run.contact_names, run.contact_forces[keep], figure.planar)
    status, said = run.status, run.message
    blow_up = blown_up(figure, run.contact_names, run.contact_forces, dt)
    if blow_up is not None:  # never a succeeded run without a word
        status, said = "failed", blow_up
    solver = step_report(spec.integrator, status, run.steps, time.perf_counter() - started, said)
    return Solved(articulated_motion("simulate", figure, run.times[keep], run.q[keep], series, solver, validity))


KIND = TaskKind("simulate", SimulateSpec, solve)

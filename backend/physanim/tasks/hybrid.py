"""Hybrid dynamics: at each degree of freedom either its force or its motion is given over time; the
complementary value is deduced (the motion of the force-given DOFs, the forces at the motion-given ones): see
simulation/hybrid.py. A motion can be given to a DOF whose coordinate is one number (a hinge, a slide, a planar
base's x, y, theta), not to a ball or free joint's rotation.
"""

from __future__ import annotations

import time
from typing import Any, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from physanim.dynamics import Figure
from physanim.limits import step_count
from physanim.models import GroundContact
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
from physanim.settings import get_settings
from physanim.simulation import plant_of
from physanim.simulation.hybrid import simulate_hybrid
from physanim.tasks.base import Solved, SpecBase, TaskKind, with_examples
from physanim.tasks.fields import check_result_size

# the given motions and forces are columns on the spec's `times`: the studio's curve editor moves a sample's time in
# all of them, and adds or deletes a sample in all of them
SERIES_MOTION = time_series("columns", times="times", motion="coordinates", min_samples=2)
SERIES_FORCE = time_series("columns", times="times", motion="forces", min_samples=2)


class HybridSpec(SpecBase):
    """Per DOF, its force or its motion over time; the other is deduced."""

    model_config = with_examples({"kind": "hybrid", "model": "double_pendulum", "times": [0.0, 0.5, 1.0, 1.5, 2.0],
                                  "motion": {"shoulder": [0.0, 0.5, 0.0, -0.5, 0.0]}})

    kind: Literal["hybrid"]
    model: ModelRef = Field(default="double_pendulum", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline")
    times: list[float] = Field(min_length=2, description="sample times (s) of the given motions and forces, "
                               "strictly increasing; the motion runs from the first to the last")
    motion: dict[str, list[float]] = Field(default_factory=dict, json_schema_extra=SERIES_MOTION,
                                           description="motion-given DOFs: name -> "
                                           "position per sample time (m or rad), followed along a cubic spline")
    force: dict[str, list[float]] = Field(default_factory=dict, json_schema_extra=SERIES_FORCE,
                                          description="force-given DOFs: name -> "
                                          "generalized force per sample time (N or N m), piecewise linear; DOFs "
                                          "named in neither are force-given with zero force")
    q0: StateGiven = Field(default=None, json_schema_extra=COORDINATES,
                           description="initial coordinates of the force-given DOFs (as simulate's "
                           "q0); motion-given DOFs start on their trajectory")
    v0: StateGiven = Field(default=None, json_schema_extra=VELOCITIES,
                           description="initial velocities of the force-given DOFs (m/s, rad/s)")
    dt: float = Field(default=0.001, gt=0, le=0.1, description="time step (s)")
    integrator: Literal["rk4", "euler"] = Field(default="rk4", description="classical RK4 or semi-implicit Euler")
    contact: bool = Field(default=True, description="the ground plane y = 0 pushes on the model's contact points")
    ground: GroundContact | None = Field(default=None, description="ground parameters; default the model's own")
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

    @model_validator(mode="after")
    def _result_fits(self) -> HybridSpec:
        steps = step_count(self.times[-1] - self.times[0], self.dt)
        check_result_size("HybridSpec", steps, self.output_every, self.model)
        return self

    @field_validator("times")
    @classmethod
    def _increasing(cls, times: list[float]) -> list[float]:
        if any(b <= a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("sample times must be strictly increasing (s)")
        limit = get_settings().max_duration_s
        if times[-1] - times[0] > limit:
            raise ValueError(f"at most {limit} s of motion are allowed on this server, got {times[-1] - times[0]:g}")
        return times

    @field_validator("motion", "force")
    @classmethod
    def _known_dofs(cls, given: dict[str, list[float]], info: ValidationInfo) -> dict[str, list[float]]:
        model, times = info.data.get("model"), info.data.get("times")
        if model is not None:
            if info.field_name == "motion":
                names = model.velocity_names()
                coordinates = model.coordinate_names()  # a DOF whose coordinate is one number: q' = v
                check_names(given, [n for n in names if n in coordinates], "a DOF whose coordinate can be given")
            else:
                check_names(given, model.velocity_names(), "a DOF")
                both = sorted(set(given) & set(info.data.get("motion", {})))
                if both:
                    raise ValueError(f"{', '.join(map(repr, both))} already have their motion given; a DOF gets "
                                     "either its force or its motion")
        for name, series in given.items():
            if times is not None and len(series) != len(times):
                raise ValueError(f"{name!r} has {len(series)} values for {len(times)} sample times")
        return given

    _initial_state = field_validator("q0", "v0")(checked_initial_state)

    @field_validator("q0", "v0")
    @classmethod
    def _state_of_force_dofs(cls, state: StateGiven, info: ValidationInfo) -> StateGiven:
        if info.data.get("model") is not None:
            followed = sorted(set(state or {}) & set(info.data.get("motion", {}))) if isinstance(state, dict) else []
            if followed:
                raise ValueError(f"{', '.join(map(repr, followed))} follow their given motion from its start")
        return state

    @field_validator("dt")
    @classmethod
    def _steps_within_limit(cls, dt: float, info: ValidationInfo) -> float:
        if (times := info.data.get("times")) is not None:
            step_count(times[-1] - times[0], dt)
        return dt


def solve(spec: HybridSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    """Integrate the force-given DOFs along the motion-given ones; deduce the forces there."""
    started = time.perf_counter()
    figure = Figure.of(spec.model)
    names = figure.velocities
    run = simulate_hybrid(plant_of(figure, contact=spec.contact, ground=spec.ground), spec.times,
                          motion={names.index(n): v for n, v in spec.motion.items()},
                          force={names.index(n): v for n, v in spec.force.items()},
                          q0=configuration(spec.model, spec.q0), v0=velocity(spec.model, spec.v0), dt=spec.dt,
                          integrator=spec.integrator, record=lambda steps: recorded(steps, spec.output_every),
                          report=report, should_stop=should_stop)
    series = {name: run.tau[:, k] for k, name in enumerate(names)}
    series |= contact_series(figure.contacts if spec.contact else (), run.contact_force, figure.planar)
    solver = step_report(spec.integrator, run.status, run.steps, time.perf_counter() - started, run.message)
    return Solved(articulated_motion("hybrid", figure, run.times, run.q, series, solver, run.validity))


KIND = TaskKind("hybrid", HybridSpec, solve)

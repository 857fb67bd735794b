"""Hybrid dynamics: at each degree of freedom either its force or its motion is given over time; the
complementary value is deduced (the motion of the force-given DOFs, the forces at the motion-given ones).

Force-given DOFs are integrated (RK4 or semi-implicit Euler) under their forces, each step holding
the value at its midpoint as simulate does; motion-given DOFs follow the not-a-knot cubic spline
through their samples, with its exact velocity and acceleration at every integrator stage. At each
stage M_ff a_f = tau_f - h_f and tau_m = h_m + M_mf a_f (dynamics.hybrid_dynamics), ground contact
included. A motion can be given to a DOF whose coordinate is one number (a hinge, a slide, a planar
base's x, y, theta), not to a ball or free joint's rotation.
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from pydantic import ConfigDict, Field, ValidationInfo, field_validator
from scipy.interpolate import CubicSpline

from physanim import dynamics as D
from physanim.models import GroundContact, Model
from physanim.motion import Motion, contact_series
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.settings import get_settings
from physanim.tasks._dynamics_common import (
    ModelRef,
    articulated_motion,
    check_names,
    checked_initial_state,
    configuration,
    recorded,
    scalar_dofs,
    step_report,
    velocity,
)
from physanim.tasks._rollout import (
    forward_function,
    hybrid_function,
    hybrid_inputs,
    hybrid_rollout,
    resimulation_defect,
    run_rollout,
)
from physanim.tasks.base import SpecBase, step_count
from physanim.tasks.simulate import StateGiven


class HybridSpec(SpecBase):
    """Per DOF, its force or its motion over time; the other is deduced."""

    # the studio opens a kind on its schema's first example (a spec the server accepts as it is)
    model_config = ConfigDict(json_schema_extra={"examples": [
        {"kind": "hybrid", "model": "double_pendulum", "times": [0.0, 0.5, 1.0, 1.5, 2.0],
                  "motion": {"shoulder": [0.0, 0.5, 0.0, -0.5, 0.0]}}]})

    kind: Literal["hybrid"]
    model: ModelRef = Field(default="double_pendulum", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline")
    times: list[float] = Field(min_length=2, description="sample times (s) of the given motions and forces, "
                               "strictly increasing; the motion runs from the first to the last")
    motion: dict[str, list[float]] = Field(default_factory=dict, description="motion-given DOFs: name -> "
                                           "position per sample time (m or rad), followed along a cubic spline")
    force: dict[str, list[float]] = Field(default_factory=dict, description="force-given DOFs: name -> "
                                          "generalized force per sample time (N or N m), piecewise linear; DOFs "
                                          "named in neither are force-given with zero force")
    q0: StateGiven = Field(default=None, description="initial coordinates of the force-given DOFs (as simulate's "
                           "q0); motion-given DOFs start on their trajectory")
    v0: StateGiven = Field(default=None, description="initial velocities of the force-given DOFs (m/s, rad/s)")
    dt: float = Field(default=0.001, gt=0, le=0.1, description="time step (s)")
    integrator: Literal["rk4", "euler"] = Field(default="rk4", description="classical RK4 or semi-implicit Euler")
    contact: bool = Field(default=True, description="the ground plane y = 0 pushes on the model's contact points")
    ground: GroundContact | None = Field(default=None, description="ground parameters; default the model's own")
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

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
                check_names(given, [names[k] for k in scalar_dofs(model)], "a DOF whose coordinate can be given")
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


def motion_mask(model: Model, spec: HybridSpec) -> tuple[bool, ...]:
    return tuple(name in spec.motion for name in model.velocity_names())


def solve(spec: HybridSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: dict[str, Any] | None = None) -> Motion:
    """Integrate the force-given DOFs along the motion-given ones; deduce the forces there."""
    started = time.perf_counter()
    model, dt = spec.model, spec.dt
    names = model.velocity_names()
    mask = motion_mask(model, spec)
    motion_dofs = [k for k in range(model.nv) if mask[k]]
    to_q = scalar_dofs(model)
    given_times = np.asarray(spec.times, dtype=float)
    t0, n = given_times[0], step_count(spec.times[-1] - spec.times[0], dt)
    positions = np.array([spec.motion[names[k]] for k in motion_dofs]).T  # (samples, motion DOFs)
    spline = CubicSpline(given_times, positions, axis=0) if motion_dofs else None

    def tau_at(t: np.ndarray) -> np.ndarray:
        out = np.zeros((len(t), model.nv))
        for name, values in spec.force.items():
            out[:, names.index(name)] = np.interp(t, given_times, values)
        return out

    def motion_at(t: np.ndarray) -> tuple[np.ndarray, ...]:
        return () if spline is None else (spline(t), spline(t, 1), spline(t, 2))

    q0, v0 = configuration(model, spec.q0), velocity(model, spec.v0)
    if spline is not None:
        start = motion_at(np.array([t0]))
        q0[[to_q[k] for k in motion_dofs]], v0[motion_dofs] = start[0][0], start[1][0]
    ground = (spec.ground or model.ground) if spec.contact else None
    rollout = hybrid_rollout(model, mask, ground, spec.integrator)
    inputs = hybrid_inputs(t0 + np.arange(n) * dt, dt, spec.integrator, tau_at, motion_at)
    run = run_rollout(rollout, np.concatenate([q0, v0]), inputs, t0=t0, dt=dt, report=report, should_stop=should_stop)
    steps = len(run.x) - 1
    keep = recorded(steps, spec.output_every)
    times, x = t0 + keep * dt, run.x[keep]
    q, v = x[:, :model.nq], x[:, model.nq:]

    # the deduced values at the recorded samples: forces at motion DOFs, accelerations at force DOFs
    a_given = np.zeros((len(keep), model.nv))
    if spline is not None:
        a_given[:, motion_dofs] = motion_at(times)[2]
    a, tau, contact_force = (np.array(r) for r in hybrid_function(model, mask, ground).map(len(keep))(
        q.T, v.T, tau_at(times).T, a_given.T))
    a, tau = a.T, tau.T
    contact_force = contact_force.T.reshape(len(keep), -1, 3)
    residual = np.array(forward_function(model, ground).map(len(keep))(q.T, v.T, tau.T)).T - a
    validity = {"equations_of_motion_residual": float(np.max(np.abs(residual)))}
    status, message = run.status, run.message
    if status == "succeeded" and len(keep) >= 2:
        defect = resimulation_defect(model, ground, times, x, tau, report=report, should_stop=should_stop)
        if defect is None:
            status, message = "cancelled", "stopped during the re-simulation"
        else:
            validity["resimulation_defect"] = defect

    series = {name: tau[:, k] for k, name in enumerate(names)}
    contacts = [c.name for c in D.articulation(model).contacts] if ground is not None else []
    series |= contact_series(contacts, contact_force, model.planar)
    solver = step_report(spec.integrator, status, steps, time.perf_counter() - started, message)
    return articulated_motion("hybrid", model, times, q, series, solver, validity)


Spec = HybridSpec

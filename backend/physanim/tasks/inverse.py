"""Inverse dynamics: a motion given as trajectories of the coordinates in; the forces that make it out.

tau = M(q) v' + C(q, v) v + g(q) - tau_passive (recursive Newton-Euler) at every sample, with v and
v' by a stated differentiation scheme (dynamics/sampled.py) or given. For a floating-base figure
the base's share of tau is split among the contact points in stance (dynamics/contact_split.py);
what no contact can explain stays at the base DOFs as the motion's unexplained force.
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from physanim import dynamics as D
from physanim.dynamics import Figure
from physanim.dynamics.contact_split import contact_kinematics, contact_wrenches, split_contacts, unexplained_forces
from physanim.dynamics.sampled import finite_differences, generalized_velocities, spline_derivatives
from physanim.models.components import components
from physanim.models.fields import ModelRef, check_names, time_series
from physanim.motion import SolverReport
from physanim.motion.build import articulated_motion, contact_series
from physanim.motion.capture import MotionCapture
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.simulation.validity import resimulation_defect
from physanim.tasks.base import Solved, SpecBase, TaskKind, with_examples
from physanim.tasks.fields import Samples, samples_or_bvh

Interval = components(("start", "end"))  # s


class InverseSpec(SpecBase):
    """The generalized forces (and, for a floating base, the contact forces) that produce a given motion."""

    model_config = with_examples({"kind": "inverse", "model": "pendulum", "trajectory": {
        "times": [0.0, 0.5, 1.0, 1.5, 2.0], "values": {"hinge": [0.0, 0.4, 0.8, 0.4, 0.0]}}})

    kind: Literal["inverse"]
    model: ModelRef = Field(default="double_pendulum", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline")
    trajectory: Samples = Field(json_schema_extra=time_series("samples", motion="coordinates", min_samples=3),
                                description="the motion: sample times (s) and, per coordinate name, its values "
                                "(m, rad; quaternion components); coordinates not named stay neutral. Or a BVH "
                                "clip, {\"bvh\": text, \"mapping\": {BVH joint: model joint}}, whose frames "
                                "become the samples (the job keeps those)")
    differentiation: Literal["finite_difference", "spline"] = Field(
        default="finite_difference", description="how velocities and accelerations come from the samples: "
        "second-order finite differences, or the not-a-knot cubic spline through them")
    velocities: dict[str, list[float]] | None = Field(default=None, description="given velocities per velocity "
                                                      "name, one per sample (m/s, rad/s); others differentiated")
    accelerations: dict[str, list[float]] | None = Field(default=None, description="given accelerations per "
                                                         "velocity name, one per sample (m/s^2, rad/s^2)")
    contact: bool = Field(default=True, description="split a floating base's forces among contact points in stance")
    friction: float | None = Field(default=None, ge=0.0, le=5.0, description="Coulomb friction coefficient of the "
                                   "contacts; default the model's ground friction")
    stance_height: float = Field(default=0.005, ge=0.0, le=1.0, description="a contact point at most this high "
                                 "(m) is in stance, unless `stance` gives the schedule")
    stance: dict[str, list[Interval]] | None = Field(
        default=None, description="contact schedule: per contact point, its stance intervals [start, end] (s); "
        "points not named are never in stance")

    _bvh_clip = field_validator("trajectory", mode="before", json_schema_input_type=Samples | MotionCapture)(
        samples_or_bvh)

    @field_validator("trajectory")
    @classmethod
    def _known_coordinates(cls, trajectory: Samples, info: ValidationInfo) -> Samples:
        if len(trajectory.times) < 3:
            raise ValueError("give at least 3 samples, so that accelerations can be differentiated")
        if (model := info.data.get("model")) is not None:
            check_names(trajectory.values, model.coordinate_names(), "a coordinate")
        return trajectory

    @field_validator("velocities", "accelerations")
    @classmethod
    def _known_velocities(cls, given: dict[str, list[float]] | None, info: ValidationInfo) -> Any:
        if given is not None and (model := info.data.get("model")) is not None:
            check_names(given, model.velocity_names(), "a velocity")
        if given is not None and (trajectory := info.data.get("trajectory")) is not None:
            for name, series in given.items():
                if len(series) != len(trajectory.times):
                    raise ValueError(f"{name!r} has {len(series)} values for {len(trajectory.times)} sample times")
        return given

    @field_validator("stance")
    @classmethod
    def _known_contacts(cls, stance: dict | None, info: ValidationInfo) -> dict | None:
        if stance is not None and (model := info.data.get("model")) is not None:
            check_names(stance, [c.name for b in model.bodies for c in b.contacts], "a contact point")
        for name, intervals in (stance or {}).items():
            if any(end < start for start, end in intervals):
                raise ValueError(f"a stance interval of {name!r} ends before it starts")
        return stance


def sampled_motion(spec: InverseSpec, figure: Figure) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(times, q, v, a) at the samples; q unit-quaternion, v and a by the spec's scheme or as given."""
    times = np.asarray(spec.trajectory.times, dtype=float)
    q = np.tile(figure.neutral_configuration(), (len(times), 1))
    for name, values in spec.trajectory.values.items():
        q[:, figure.coordinates.index(name)] = values
    q = figure.normalized(q)
    differentiate = spline_derivatives if spec.differentiation == "spline" else finite_differences
    v, a = generalized_velocities(figure, q, *differentiate(times, q))
    for given, into in ((spec.velocities, v), (spec.accelerations, a)):
        for name, values in (given or {}).items():
            into[:, figure.velocities.index(name)] = values
    return times, q, v, a


def in_stance(spec: InverseSpec, names: tuple[str, ...], times: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """(N, n_c) bool: by the schedule when given, else by the height of each point."""
    if spec.stance is None:
        return positions[:, :, 1] <= spec.stance_height
    out = np.zeros((len(times), len(names)), dtype=bool)
    for c, name in enumerate(names):
        for start, end in spec.stance.get(name, []):
            out[:, c] |= (times >= start) & (times <= end)
    return out


def solve(spec: InverseSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    """RNEA at every sample, the contact split, and the validity figures."""
    started = time.perf_counter()
    figure = Figure.of(spec.model)
    times, q, v, a = sampled_motion(spec, figure)
    n = len(times)
    tau = D.inverse_dynamics(figure, q, v, a)
    names = figure.contacts if spec.contact and figure.floating_base_dofs else ()
    forces, generalized = np.zeros((n, len(names), 3)), tau.copy()
    status, message = "succeeded", f"inverse dynamics at {n} samples"
    f_ext = np.zeros((n, 6, len(figure.bodies)))
    if names:
        positions, jacobians = contact_kinematics(figure, q)
        mu = figure.model.ground.friction if spec.friction is None else spec.friction
        forces, generalized, done = split_contacts(figure, tau, in_stance(spec, names, times, positions), jacobians,
                                                   mu, report=report, should_stop=should_stop)
        if done < n:
            status, message = "cancelled", f"stopped after {done} of {n} samples"
            times, q, v, a, tau, positions, f_ext = (x[:done] for x in (times, q, v, a, tau, positions, f_ext))
        f_ext = contact_wrenches(figure, positions, forces)
    validity = {"equations_of_motion_residual":
                float(np.max(np.abs(D.forward_dynamics(figure, q, v, generalized, f_ext=f_ext) - a)))}
    validity |= unexplained_forces(figure, generalized)
    if status == "succeeded":
        # tau (all DOFs, contacts' share included) drives the figure as the ground did: no ground here
        defect = resimulation_defect(figure, None, times, np.hstack([q, v]), tau, report=report,
                                     should_stop=should_stop)
        if defect is None:
            status, message = "cancelled", "stopped during the re-simulation"
        else:
            validity["resimulation_defect"] = defect
    base = list(figure.floating_base_dofs)
    series = {name: generalized[:, k] for k, name in enumerate(figure.velocities)}
    series |= contact_series(names, forces, figure.planar)
    solver = SolverReport(name="rnea+nnls" if names else "rnea", status=status, return_status=message,
                          iterations=len(times), objective=float(np.sum(generalized[:, base] ** 2)) if base else None,
                          wall_time_s=time.perf_counter() - started)
    return Solved(articulated_motion("inverse", figure, times, q, series, solver, validity))


KIND = TaskKind("inverse", InverseSpec, solve)

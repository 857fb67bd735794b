"""Inverse dynamics: a motion given as trajectories of the coordinates in; the forces that make it out.

tau = M(q) v' + C(q, v) v + g(q) - tau_passive (recursive Newton-Euler) at every sample, with v and
v' by a stated differentiation scheme (see _differentiation) or given. For a floating-base figure
the base's share of tau is split among the contact points in stance (_contact_split); what no
contact can explain stays at the base DOFs as the motion's unexplained force.
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from pydantic import ConfigDict, Field, ValidationInfo, field_validator

from physanim import dynamics as D
from physanim.models import Model
from physanim.motion import Motion, SolverReport, contact_series
from physanim.progress import Progress, ReportFn, StopFn, never_stop, no_report
from physanim.tasks import _contact_split as contact
from physanim.tasks._differentiation import finite_differences, generalized_velocities, spline_derivatives
from physanim.tasks._dynamics_common import (
    ModelRef,
    Samples,
    articulated_motion,
    base_parts,
    check_names,
    floating_base_dofs,
    normalize_quaternions,
)
from physanim.tasks._rollout import resimulation_defect
from physanim.tasks.base import SpecBase

CHUNK = 256  # samples between progress reports of the contact split


class InverseSpec(SpecBase):
    """The generalized forces (and, for a floating base, the contact forces) that produce a given motion."""

    # the studio opens a kind on its schema's first example (a spec the server accepts as it is)
    model_config = ConfigDict(json_schema_extra={"examples": [
        {"kind": "inverse", "model": "pendulum",
                  "trajectory": {"times": [0.0, 0.5, 1.0, 1.5, 2.0], "values": {"hinge": [0.0, 0.4, 0.8, 0.4, 0.0]}}}]})

    kind: Literal["inverse"]
    model: ModelRef = Field(default="double_pendulum", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline")
    trajectory: Samples = Field(description="the motion: sample times (s) and, per coordinate name, its values "
                                "(m, rad; quaternion components); coordinates not named stay neutral")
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
    stance: dict[str, list[tuple[float, float]]] | None = Field(
        default=None, description="contact schedule: per contact point, its stance intervals [start, end] (s); "
        "points not named are never in stance")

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


def sampled_motion(spec: InverseSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(times, q, v, a) at the samples; q unit-quaternion, v and a by the spec's scheme or as given."""
    model = spec.model
    times = np.asarray(spec.trajectory.times, dtype=float)
    q = np.tile(D.neutral_configuration(model), (len(times), 1))
    names = model.coordinate_names()
    for name, values in spec.trajectory.values.items():
        q[:, names.index(name)] = values
    q = normalize_quaternions(model, q)
    differentiate = spline_derivatives if spec.differentiation == "spline" else finite_differences
    qd, qdd = differentiate(times, q)
    v, a = generalized_velocities(model, q, qd, qdd)
    velocity_names = model.velocity_names()
    for given, into in ((spec.velocities, v), (spec.accelerations, a)):
        for name, values in (given or {}).items():
            into[:, velocity_names.index(name)] = values
    return times, q, v, a


def in_stance(spec: InverseSpec, names: list[str], times: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """(N, n_c) bool: by the schedule when given, else by the height of each point."""
    if spec.stance is None:
        return positions[:, :, 1] <= spec.stance_height
    out = np.zeros((len(times), len(names)), dtype=bool)
    for c, name in enumerate(names):
        for start, end in spec.stance.get(name, []):
            out[:, c] |= (times >= start) & (times <= end)
    return out


def external_forces(model: Model, positions: np.ndarray, forces: np.ndarray) -> np.ndarray:
    """(N, 6, n_bodies) world spatial forces [p x f; f] of contact forces (N, n_c, 3) at their points."""
    art = D.articulation(model)
    bodies = list(art.bodies)
    out = np.zeros((len(positions), 6, len(bodies)))
    for c, site in enumerate(art.contacts):
        k = bodies.index(site.body)
        out[:, :3, k] += np.cross(positions[:, c], forces[:, c])
        out[:, 3:, k] += forces[:, c]
    return out


def solve(spec: InverseSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: dict[str, Any] | None = None) -> Motion:
    """RNEA at every sample, the contact split, and the validity figures."""
    started = time.perf_counter()
    model = spec.model
    times, q, v, a = sampled_motion(spec)
    n = len(times)
    tau = D.inverse_dynamics(model, q, v, a)
    art = D.articulation(model)
    base = floating_base_dofs(model)
    names = [c.name for c in art.contacts] if spec.contact and base else []
    forces = np.zeros((n, len(names), 3))
    generalized = tau.copy()  # becomes the forces left after the contacts: joint torques, and the base residual
    status, message = "succeeded", f"inverse dynamics at {n} samples"
    if names:
        positions, jacobians = contact.contact_kinematics(model, q)
        stance = in_stance(spec, names, times, positions)
        edges = contact.friction_edges(model.ground.friction if spec.friction is None else spec.friction,
                                       model.planar)
        for k in range(n):
            if k % CHUNK == 0 and k:
                report(Progress(iteration=k, message=f"contact forces: sample {k} of {n}"))
                if should_stop():
                    status, message, n = "cancelled", f"stopped after {k} of {n} samples", k
                    break
            split = contact.split_base_force(tau[k, base], jacobians[k], base, stance[k], edges)
            forces[k] = split.forces
            generalized[k] -= np.einsum("cj,cjn->n", split.forces, jacobians[k])
        times, q, v, a, tau, forces, generalized = (x[:n] for x in (times, q, v, a, tau, forces, generalized))
        f_ext = external_forces(model, positions[:n], forces)
    else:
        f_ext = np.zeros((n, 6, len(model.bodies)))
    validity = {"equations_of_motion_residual":
                float(np.max(np.abs(D.forward_dynamics(model, q, v, generalized, f_ext=f_ext) - a)))}
    validity |= unexplained_figures(model, base, generalized)
    if status == "succeeded":
        # tau (all DOFs, contacts' share included) drives the figure as the ground did: no ground here
        defect = resimulation_defect(model, None, times, np.hstack([q, v]), tau, report=report,
                                     should_stop=should_stop)
        if defect is None:
            status, message = "cancelled", "stopped during the re-simulation"
        else:
            validity["resimulation_defect"] = defect
    series = {name: generalized[:, k] for k, name in enumerate(model.velocity_names())}
    series |= contact_series(names, forces, model.planar)
    solver = SolverReport(name="rnea+nnls" if names else "rnea", status=status, return_status=message,
                          iterations=n, objective=float(np.sum(generalized[:, base] ** 2)) if base else None,
                          wall_time_s=time.perf_counter() - started)
    return articulated_motion("inverse", model, times, q, series, solver, validity)


def unexplained_figures(model: Model, base: list[int], generalized: np.ndarray) -> dict[str, float]:
    """Forces the motion needs where nothing can apply them: at the floating base (no contact explains
    them), at joints without an actuator, and beyond the actuators' limits (N or N m)."""
    out: dict[str, float] = {}
    if base:
        linear, angular = base_parts(model)
        out["unexplained_base_force_N"] = float(np.max(np.linalg.norm(generalized[:, linear], axis=1)))
        out["unexplained_base_moment_Nm"] = float(np.max(np.linalg.norm(generalized[:, angular], axis=1)))
    low, high = np.zeros(model.nv), np.zeros(model.nv)
    for drive in D.articulation(model).drives:  # what the actuators can give at each DOF, gear included
        ends = (drive.gear * drive.lower, drive.gear * drive.upper)
        low[drive.v_index] += min(ends)
        high[drive.v_index] += max(ends)
    actuated = {drive.v_index for drive in D.articulation(model).drives}
    passive = [k for k in range(model.nv) if k not in actuated and k not in base]
    if passive:
        out["unactuated_joint_force_max"] = float(np.max(np.abs(generalized[:, passive])))
    if actuated:
        dofs = sorted(actuated)
        excess = np.maximum(generalized[:, dofs] - high[dofs], low[dofs] - generalized[:, dofs])
        out["actuator_limit_excess"] = float(max(0.0, np.max(excess)))
    return out


Spec = InverseSpec

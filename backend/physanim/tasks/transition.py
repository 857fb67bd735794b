"""The `transition` task: from one given motion into another (Rose et al. 1996), by spacetime.

Each clip is another job's Motion (`job`, copied in when the job is submitted) or samples given
inline; the first is left at `first.leave`, the second entered at `second.enter`. The transition
is solved by the control-point transcription (spacetime/transition.py says how), and the Motion is
clip A up to its seam, the transition, then clip B (moved along the floor to where the transition
ends), with the two seams marked and two baselines as ghosts. Validity compares what the three
transitions need: torque RMS and peak, and the base force no contact explains.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from physanim.dynamics.api import body_poses
from physanim.dynamics.figure import Figure
from physanim.models.checks import FieldErrors
from physanim.models.fields import inline_if_stored
from physanim.models.library import UnknownModelError, load_model
from physanim.models.schema import Model
from physanim.motion import BodyTrack, Ghost, Seam
from physanim.motion.build import articulated_motion, contact_series
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime import transition as tr
from physanim.spacetime.clips import Clip, ground_contacts
from physanim.spacetime.motion import solution_motion
from physanim.tasks.base import Lookup, Solved, SpecBase, SpecReferenceError, TaskKind, with_examples


class ClipSpec(SpecBase):
    """A given motion: another job's (`job`) or samples (`times`, `coordinates` of every coordinate)."""

    job: str | None = Field(default=None, max_length=64, description="id of a finished job whose Motion this is")
    times: list[float] | None = Field(default=None, min_length=4, max_length=20_000, description="s, increasing")
    coordinates: dict[str, list[float]] | None = Field(default=None, description="coordinate -> value per time")

    @model_validator(mode="after")
    def _given(self) -> ClipSpec:
        if self.job is None and (self.times is None or self.coordinates is None):
            raise ValueError("give a job id, or times and coordinates")
        if self.times is not None:
            if np.any(np.diff(self.times) <= 0):
                raise ValueError("times must increase strictly")
            for name, values in (self.coordinates or {}).items():
                if len(values) != len(self.times):
                    raise ValueError(f"coordinates.{name} has {len(values)} values for {len(self.times)} times")
        return self

    def clip(self, names: list[str]) -> Clip:
        return Clip(np.asarray(self.times, float), np.stack([self.coordinates[n] for n in names], axis=1))


class FirstClip(ClipSpec):
    leave: float = Field(ge=0.0, le=1e4, description="s, in this clip's time: where the transition starts")


class SecondClip(ClipSpec):
    enter: float = Field(ge=0.0, le=1e4, description="s, in this clip's time: where the transition ends")


class TransitionSpec(SpecBase):
    """A transition between two given motions, found by spacetime constraints."""

    model_config = with_examples({
        "kind": "transition", "model": "pendulum", "duration": 1.0,
        "first": {"times": [0, 0.5, 1, 1.5, 2], "coordinates": {"hinge": [0, 0.2, 0.4, 0.6, 0.8]}, "leave": 1.0},
        "second": {"times": [0, 0.5, 1, 1.5, 2], "coordinates": {"hinge": [2.0, 2.0, 2.0, 2.0, 2.0]}, "enter": 0.5}})

    kind: Literal["transition"]
    model: str | Model = Field(description="a built-in model's name, or a model given inline")
    first: FirstClip
    second: SecondClip
    duration: float | None = Field(default=None, gt=0.0, le=20.0, description="s; none: free within the bounds")
    min_duration: float | None = Field(default=None, gt=0.0, le=20.0, description="s, for a free duration")
    max_duration: float | None = Field(default=None, gt=0.0, le=20.0, description="s, for a free duration")
    steps: int = Field(default=30, ge=4, le=400, description="collocation intervals of the transition")
    control_points: int | None = Field(default=None, ge=4, le=403, description="per coordinate and contact phase; "
                                       "default a span per collocation interval")
    max_iterations: int = Field(default=500, ge=1, le=5000)

    @field_validator("model")
    @classmethod
    def _stored_inline(cls, value: str | Model) -> str | Model:
        return inline_if_stored(value)  # an imported model goes into the job whole

    @model_validator(mode="after")
    def _consistent(self) -> TransitionSpec:
        errors = FieldErrors()
        if isinstance(self.model, str):
            try:
                load_model(self.model)
            except UnknownModelError as err:
                errors.add(("model",), self.model, "unknown_model", str(err))
                errors.raise_if_any("TransitionSpec")
        if self.duration is None and (self.min_duration is None or self.max_duration is None):
            errors.add(("duration",), None, "missing", "give a duration, or min_duration and max_duration for a "
                                                        "free one")
        elif self.duration is None and self.min_duration > self.max_duration:  # type: ignore[operator]
            errors.add(("min_duration",), self.min_duration, "value_error", "min_duration is above max_duration")
        names = self.the_model().coordinate_names()
        for field, clip, which in (("first", self.first, "leave"), ("second", self.second, "enter")):
            if clip.times is None:
                continue  # a job's clip, checked once copied in
            missing = [n for n in names if n not in (clip.coordinates or {})]
            if missing:
                errors.add((field, "coordinates"), sorted(clip.coordinates or {}), "missing_coordinates",
                           f"the clip lacks {', '.join(missing)} of model {self.the_model().name} (it needs "
                           f"{', '.join(names)})")
            at = getattr(clip, which)
            if not clip.times[0] <= at <= clip.times[-1]:
                errors.add((field, which), at, "outside_clip",
                           f"{at} s is outside the clip ({clip.times[0]} to {clip.times[-1]} s)")
        if self.control_points is not None and self.control_points > self.steps // 2 + 3:
            errors.add(("control_points",), self.control_points, "value_error",
                       f"at most {self.steps // 2 + 3} (a span per collocation interval of the shortest contact phase)")
        errors.raise_if_any("TransitionSpec")
        return self

    def the_model(self) -> Model:
        return load_model(self.model) if isinstance(self.model, str) else self.model


def resolve(spec: TransitionSpec, lookup: Lookup) -> TransitionSpec:
    """Each clip named by job gets that job's times and coordinates."""
    data = spec.model_dump(mode="json")
    for field in ("first", "second"):
        clip = getattr(spec, field)
        if clip.job is None or clip.times is not None:
            continue
        found = lookup(clip.job)
        if found is None:
            raise SpecReferenceError((field, "job"), f"no finished job {clip.job!r} with a Motion")
        data[field] |= {"times": found.motion["times"], "coordinates": found.motion.get("coordinates") or {}}
    return TransitionSpec.model_validate(data)  # checked as if typed in: coordinates, seam times


def _ghost(name: str, label: str, figure: Figure, q: np.ndarray, needs: tr.Needs) -> Ghost:
    poses = body_poses(figure, q)
    return Ghost(name=name, label=label, coordinates={n: q[:, k].tolist() for k, n in enumerate(figure.coordinates)},
                 forces={n: needs.u[:, k].tolist() for k, n in enumerate(figure.actuators)},
                 bodies={b: BodyTrack(position=p.tolist(), quaternion=r.tolist()) for b, (p, r) in poses.items()})


def solve(spec: TransitionSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    for field in ("first", "second"):
        if getattr(spec, field).times is None:
            raise ValueError(f"{field}.job: a job's Motion is copied in when the job is submitted (POST /api/jobs); "
                             "without one, give the clip's times and coordinates")
    model = spec.the_model()
    figure, names = Figure.of(model), model.coordinate_names()
    a, b = spec.first.clip(names), spec.second.clip(names)
    leave, enter = spec.first.leave, spec.second.enter
    solution, seams, tries = tr.solve_transition(
        model, a, leave, b, enter, steps=spec.steps, duration=spec.duration, min_duration=spec.min_duration,
        max_duration=spec.max_duration, control_points=spec.control_points, max_iterations=spec.max_iterations,
        report=report, should_stop=should_stop)
    problem = solution.problem
    keep = solution.unique()
    tau, q_t = solution.t[keep], solution.q[keep]
    D = float(solution.durations.sum())
    shift = tr.clip_shift(model, seams, q_t[-1])
    phase_contacts = [problem.phases[i].contacts for i in solution.phase[keep]]
    own = tr.needs(model, q_t, solution.v[keep], solution.a[keep], phase_contacts)
    baselines = {"crossfade": tr.crossfade(a, leave, b, enter, shift, D, tau),
                 "hermite": tr.hermite(seams, shift, D, tau)}
    validity = tr.figures("transition", own) | {
        "transition_duration_s": D, "clip_b_shift_x_m": float(shift[seams.free[0]]) if seams.free else 0.0,
        "clip_b_shift_y_m": float(shift[seams.free[1]]) if len(seams.free) > 1 else 0.0,
        "transition_own_torque_rms_Nm": float(np.sqrt(np.mean(solution.u[keep] ** 2)))} | {
        f"start_{name}_objective": float(z.result.objective) for name, z in tries.items()}
    needs = {}
    motions = {"transition": (q_t, solution.v[keep])} | {n: (q, v) for n, (q, v, _) in baselines.items()}
    for name, (q, v, acc) in baselines.items():
        needs[name] = tr.needs(model, q, v, acc, tr.touching(figure, q, phase_contacts))
        validity |= tr.figures(name, needs[name])
    for name, (q, _) in motions.items():  # past the model's joint limits (not imposed): said, never hidden
        validity[f"{name}_joint_limit_excess"] = tr.limit_excess(model, seams, q)
    for name, (_, v) in motions.items():  # a jump in velocity at a seam is an impulse no figure of the above
        validity[f"{name}_seam_velocity_jump"] = float(max(np.abs(v[0] - seams.v_leave).max(),  # counts
                                                           np.abs(v[-1] - seams.v_enter).max()))

    # the composed motion: A before its seam, the transition, B after its seam (moved by `shift`)
    before, after = a.times < leave, b.times > enter
    qa, va, aa = a.state(a.times[before])
    qb, vb, ab = b.state(b.times[after])
    clip_a = tr.needs(model, qa, va, aa, [ground_contacts(figure, x) for x in qa])
    clip_b = tr.needs(model, qb + shift, vb, ab, [ground_contacts(figure, x) for x in qb])
    times = np.concatenate([a.times[before], leave + tau, leave + D + b.times[after] - enter])
    q_all = np.concatenate([qa, q_t, qb + shift])
    transition = solution_motion(solution, kind="transition", validity=validity)
    u_all = np.concatenate([clip_a.u, solution.u[keep], clip_b.u])
    f_all = np.concatenate([clip_a.force, solution.force[keep], clip_b.force])
    forces = {n: u_all[:, k] for k, n in enumerate(figure.actuators)} | contact_series(figure.contacts, f_all,
                                                                                         figure.planar)
    motion = articulated_motion("transition", figure, times, q_all, forces, transition.solver, transition.validity,
                                violated=transition.violated_constraints, solver_state=transition.solver_state)
    motion.control_points = transition.control_points
    if motion.control_points is not None:
        motion.control_points.times = (np.asarray(motion.control_points.times) + leave).tolist()
    motion.seams = [Seam(time=leave, label=f"leave clip A at {leave:g} s"),
                    Seam(time=leave + D, label=f"enter clip B at {enter:g} s")]
    labels = {"crossfade": "linear cross-fade", "hermite": "cubic Hermite"}
    for name, (q, _, _) in baselines.items():
        full = np.concatenate([qa, q, qb + shift])
        need = tr.Needs(np.concatenate([clip_a.u, needs[name].u, clip_b.u]), f_all, np.zeros(0), np.zeros(0))
        motion.ghosts.append(_ghost(name, labels[name], figure, full, need))
    return Solved(motion, None)


KIND = TaskKind("transition", TransitionSpec, solve, resolve=resolve)

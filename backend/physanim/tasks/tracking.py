"""The `tracking` task: dynamic objects follow invisible targets, each with its controller, together.

Objects: particles (a point mass with a PD servo towards its keyframed target), figures (a
built-in model with computed torque or a joint PD servo tracking a joint reference, or a
Cartesian servo pulling a body point along a keyframed path, or no controller at all: a
passive object such as a carried bar). Coordination rules: `formation` (members follow the
leader's path at fixed offsets), `separation` (particles closer than a radius push apart),
`attach` (a stiff spring-damper between two body points: a grasp of a shared object).

All objects are merged into one model and simulated as one closed loop (control/scene.py, scene_run.py). The
result reports each object's tracking error over time (in the Motion's `forces` as
`error:<name>`, beside the torques) and its RMS, largest and final values in `validity`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from physanim.control.paths import Interpolation, KeyframedPath
from physanim.models.library import list_models, load_model
from physanim.motion import Motion
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks.base import DurationLimit, SpecBase, SpecReferenceError, dt_within_step_limit

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
Name = Annotated[str, Field(min_length=1, max_length=32, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
Vec3 = tuple[float, float, float]


class Gains(BaseModel):
    model_config = _STRICT
    kp: float = Field(default=50.0, ge=0.0, le=1e6, description="stiffness (N/m for points; 1/s^2 for computed "
                                                                "torque; N m/rad for a joint servo)")
    kd: float = Field(default=10.0, ge=0.0, le=1e6, description="damping (N s/m; 1/s; N m s/rad)")


class Particle(BaseModel):
    model_config = _STRICT
    type: Literal["particle"]
    name: Name
    mass: float = Field(default=1.0, gt=0.0, le=1e4, description="kg")
    start: Vec3 = Field(default=(0.0, 0.0, 0.0), description="initial position (m)")
    velocity: Vec3 = Field(default=(0.0, 0.0, 0.0), description="initial velocity (m/s)")
    target: KeyframedPath | None = Field(default=None, description="keyframed [x, y, z] (m); none for a formation "
                                                                   "member, which follows its leader")
    servo: Gains = Field(default_factory=Gains)
    max_force: float = Field(default=1e3, gt=0.0, le=1e6, description="thrust limit per axis (N)")
    radius: float = Field(default=0.05, gt=0.0, le=10.0, description="display radius (m)")

    @field_validator("target")
    @classmethod
    def _three(cls, target: KeyframedPath | None) -> KeyframedPath | None:
        if target is not None and target.size != 3:
            raise ValueError(f"a particle's target keyframes are [x, y, z] (m), not {target.size} values")
        return target


class MotionReference(BaseModel):
    """Joint trajectories sampled in time: given as samples, or as another job's id (`job`), whose Motion's
    coordinates the server copies in here when the job is submitted (so the spec keeps what it tracked)."""

    model_config = _STRICT
    job: str | None = Field(default=None, min_length=1, max_length=64,
                            description="id of a finished job whose Motion to track (instead of times/coordinates)")
    times: list[float] | None = Field(default=None, min_length=2, max_length=200_000, description="s, increasing")
    coordinates: dict[str, list[float]] | None = Field(default=None, description="coordinate name -> value per "
                                                                                 "sample (rad or m)")
    interpolation: Interpolation = "cubic"

    @model_validator(mode="after")
    def _shapes(self) -> MotionReference:
        if (self.times is None) != (self.coordinates is None):
            raise ValueError("give times and coordinates together (or a job's id)")
        if self.times is None:
            if self.job is None:
                raise ValueError("give times and coordinates, or the id of a job to track")
            return self
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("times must increase strictly")
        bad = [n for n, v in self.coordinates.items() if len(v) != len(self.times)]
        if bad:
            raise ValueError(f"coordinates {bad} need one value per time ({len(self.times)})")
        return self

    @property
    def resolved(self) -> bool:
        return self.times is not None


class EndEffector(BaseModel):
    model_config = _STRICT
    body: str = Field(min_length=1, max_length=64, description="body of the model")
    point: Vec3 = Field(default=(0.0, 0.0, 0.0), description="in the body's frame (m)")
    target: KeyframedPath = Field(description="keyframed [x, y, z] (m)")


class Figure(BaseModel):
    model_config = _STRICT
    type: Literal["figure"]
    name: Name
    model: str = Field(description="a built-in model")
    origin: Vec3 = Field(default=(0.0, 0.0, 0.0), description="where its root joints sit in the world (m); models "
                                                              "with a floating base are placed by q0 instead")
    q0: dict[str, float] = Field(default_factory=dict, description="initial coordinates by name (others zero)")
    controller: Literal["computed_torque", "pd", "cartesian", "none"] = "computed_torque"
    gains: Gains = Field(default_factory=lambda: Gains(kp=400.0, kd=40.0))
    gravity_compensation: bool = Field(default=True, description="pd and cartesian: add g(q) to the servo")
    joints: dict[str, KeyframedPath] | None = Field(default=None, description="reference per coordinate (one value "
                                                                              "per keyframe); others hold q0")
    reference: MotionReference | None = None
    end_effector: EndEffector | None = Field(default=None, description="cartesian: the point and its target")

    @field_validator("model")
    @classmethod
    def _known(cls, name: str) -> str:
        if name not in list_models():
            raise ValueError(f"unknown model '{name}'; built-in models: {', '.join(list_models())}")
        return name

    @model_validator(mode="after")
    def _consistent(self) -> Figure:
        from physanim.control.scene import check_figure

        check_figure(self)
        return self


TrackedObject = Annotated[Particle | Figure, Field(discriminator="type")]


class Formation(BaseModel):
    model_config = _STRICT
    type: Literal["formation"]
    leader: Name
    offsets: dict[str, Vec3] = Field(description="member -> offset from the leader's target (m)")


class SeparationRule(BaseModel):
    model_config = _STRICT
    type: Literal["separation"]
    radius: float = Field(default=0.5, gt=0.0, le=100.0, description="particles closer than this push apart (m)")
    stiffness: float = Field(default=200.0, ge=0.0, le=1e6, description="N/m of overlap")


class Anchor(BaseModel):
    model_config = _STRICT
    object: Name
    body: str | None = Field(default=None, description="body of a figure; a particle's is its mass")
    point: Vec3 = Field(default=(0.0, 0.0, 0.0), description="in the body's frame (m)")


class Attach(BaseModel):
    model_config = _STRICT
    type: Literal["attach"]
    a: Anchor
    b: Anchor
    stiffness: float = Field(default=5000.0, ge=0.0, le=1e7, description="N/m")
    damping: float = Field(default=100.0, ge=0.0, le=1e5, description="N s/m")


Rule = Annotated[Formation | SeparationRule | Attach, Field(discriminator="type")]


class TrackingSpec(SpecBase):
    """Objects follow invisible targets; the rules say how they keep together."""

    # the studio opens a kind on its schema's first example (a spec the server accepts as it is)
    model_config = ConfigDict(json_schema_extra={"examples": [
        {"kind": "tracking", "duration": 3.0, "objects": [
                  {"type": "figure", "name": "arm", "model": "double_pendulum", "controller": "computed_torque",
                   "gains": {"kp": 400, "kd": 40},
                   "joints": {"shoulder": {"keyframes": [{"time": 0, "value": [0]}, {"time": 1, "value": [1.2]},
                                                          {"time": 3, "value": [-0.6]}]},
                              "elbow": {"keyframes": [{"time": 0, "value": [0]}, {"time": 1.5, "value": [-1.5]},
                                                       {"time": 3, "value": [0]}]}}}]}]})

    kind: Literal["tracking"]
    objects: list[TrackedObject] = Field(min_length=1, max_length=32)
    coordination: list[Rule] = Field(default_factory=list, max_length=32)
    gravity: float = Field(default=-9.81, ge=-100.0, le=100.0, description="along y, for every object (m/s^2)")
    duration: DurationLimit = Field(default=3.0, gt=0.0, description="s")
    dt: float = Field(default=1e-3, ge=1e-5, le=0.05, description="simulation step (s)")
    integrator: Literal["rk4", "euler"] = "rk4"

    _steps_within_limit = field_validator("dt")(dt_within_step_limit)

    @field_validator("coordination")
    @classmethod
    def _rules(cls, rules: list, info: ValidationInfo) -> list:
        from physanim.control.scene import check_rules

        check_rules(info.data.get("objects") or [], rules)
        return rules


def prepare(spec: TrackingSpec) -> None:
    from physanim.control.scene import build_scene

    build_scene(spec)


def solve(spec: TrackingSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: dict | None = None) -> Motion:
    from physanim.control.scene import build_scene
    from physanim.control.scene_run import run_scene

    for k, obj in enumerate(spec.objects):
        if getattr(obj, "reference", None) is not None and not obj.reference.resolved:
            raise ValueError(f"objects.{k}.reference.job: a job's Motion is copied in by the server when the job "
                             "is submitted (POST /api/jobs); without one, give the reference's times and coordinates")
    started = time.perf_counter()
    scene = build_scene(spec)
    return run_scene(scene, spec, report=report, should_stop=should_stop, started=started)


def resolve(spec: TrackingSpec, motion_of: Callable[[str], dict[str, Any] | None]) -> TrackingSpec:
    """The spec with every `reference.job` replaced by that job's Motion coordinates (the figure's own).
    motion_of(job id) -> the finished job's Motion (parsed JSON), or None."""
    objects = list(spec.objects)
    for k, obj in enumerate(objects):
        ref = getattr(obj, "reference", None)
        if ref is None or ref.resolved:
            continue
        loc = ("objects", k, "reference", "job")
        motion = motion_of(ref.job or "")
        if motion is None:
            raise SpecReferenceError(loc, f"no finished job {ref.job!r} with a Motion to track")
        names = load_model(obj.model).coordinate_names()
        coordinates = {n: v for n, v in (motion.get("coordinates") or {}).items() if n in names}
        if not coordinates:
            raise SpecReferenceError(loc, f"the Motion of job {ref.job!r} has none of the coordinates of model "
                                           f"'{obj.model}' ({', '.join(names)})")
        reference = MotionReference(job=ref.job, times=motion["times"], coordinates=coordinates,
                                    interpolation=ref.interpolation)
        objects[k] = obj.model_copy(update={"reference": reference})
    # validated again as a whole: the copied coordinates meet the same checks as samples typed in
    return TrackingSpec.model_validate({**spec.model_dump(mode="json"),
                                        "objects": [o.model_dump(mode="json") for o in objects]})


Spec = TrackingSpec

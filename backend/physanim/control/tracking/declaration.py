"""A tracking scene as a person declares it: objects that follow invisible targets, and the rules that
keep them together.

Objects: particles (a point mass with a PD servo towards its keyframed target), figures (a
built-in model with computed torque or a joint PD servo tracking a joint reference, or a
Cartesian servo pulling a body point along a keyframed path, or the time-varying LQR that replays
a motion on any figure, floating base and underactuated ones in contact included (replay.py), or
no controller at all: a passive object such as a carried bar). Coordination rules: `formation` (members follow the
leader's path at fixed offsets), `separation` (particles closer than a radius push apart),
`attach` (a stiff spring-damper between two body points: a grasp of a shared object).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from physanim.control.paths import Interpolation, KeyframedPath
from physanim.limits import DurationLimit, dt_within_step_limit
from physanim.models.components import components
from physanim.models.fields import COORDINATES, ModelRef, time_series
from physanim.motion.capture import MotionCapture

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
Name = Annotated[str, Field(min_length=1, max_length=32, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
Vec3 = components("xyz")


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
    torques: dict[str, list[float]] | None = Field(default=None, description="actuator name -> torque per sample "
                                                   "(N m, gear included): the motion's own, fed forward by 'lqr'; "
                                                   "copied from a job's Motion with its coordinates")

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
        bad = [n for n, v in {**self.coordinates, **(self.torques or {})}.items() if len(v) != len(self.times)]
        if bad:
            raise ValueError(f"coordinates and torques {bad} need one value per time ({len(self.times)})")
        return self

    @property
    def resolved(self) -> bool:
        return self.times is not None


class EndEffector(BaseModel):
    model_config = _STRICT
    body: str = Field(min_length=1, max_length=64, description="body of the model")
    point: Vec3 = Field(default=(0.0, 0.0, 0.0), description="in the body's frame (m)")
    target: KeyframedPath = Field(description="keyframed [x, y, z] (m)")


class Push(BaseModel):
    model_config = _STRICT
    body: str = Field(min_length=1, max_length=64, description="body of the model, pushed at its origin")
    force: Vec3 = Field(description="world frame (N)")
    start: float = Field(ge=0.0, le=1e4, description="s")
    duration: float = Field(gt=0.0, le=1e4, description="s")


class Mismatch(BaseModel):
    """How the simulated world differs from the one the controller was designed for (its robustness)."""

    model_config = _STRICT
    masses: dict[str, Annotated[float, Field(ge=0.1, le=10.0)]] = Field(
        default_factory=dict, description="body -> factor on its mass and inertia in the simulation only")
    pushes: list[Push] = Field(default_factory=list, max_length=16, description="forces on bodies over time windows")


class LqrWeights(BaseModel):
    """The LQR's cost per second: position and velocity errors against effort (torque over its limit)."""

    model_config = _STRICT
    position: float = Field(default=100.0, gt=0.0, le=1e6, description="per (m or rad)^2 of a coordinate's error")
    velocity: float = Field(default=1.0, ge=0.0, le=1e6, description="per (m/s or rad/s)^2")
    effort: float = Field(default=1.0, gt=0.0, le=1e6, description="per (torque / its limit)^2")
    final: float = Field(default=10.0, ge=0.0, le=1e6, description="the end state's error, as this many seconds "
                                                                   "of the running cost")
    iterations: int = Field(default=100, ge=0, le=500, description="iLQR iterations for the nominal (0: the gains "
                                                                  "about the reference itself)")


class Figure(BaseModel):
    model_config = _STRICT
    type: Literal["figure"]
    name: Name
    model: ModelRef = Field(description="a built-in or stored (imported) model's name, or a whole model inline")
    origin: Vec3 = Field(default=(0.0, 0.0, 0.0), description="where its root joints sit in the world (m); models "
                                                              "with a floating base are placed by q0 instead")
    q0: dict[str, float] = Field(default_factory=dict, json_schema_extra=COORDINATES,
                                 description="initial coordinates by name (others zero)")
    controller: Literal["computed_torque", "pd", "cartesian", "lqr", "none"] = Field(
        default="computed_torque", description="lqr: replays `reference` on any figure (floating base, "
        "underactuated, in contact): the iLQR nominal of the simulation and time-varying LQR gains about it")
    gains: Gains = Field(default_factory=lambda: Gains(kp=400.0, kd=40.0))
    gravity_compensation: bool = Field(default=True, description="pd and cartesian: add g(q) to the servo")
    joints: dict[str, KeyframedPath] | None = Field(default=None, json_schema_extra=time_series(
        "keyframes", motion="coordinates", qualified_by="name"), description="reference per coordinate (one value "
                                                                              "per keyframe); others hold q0")
    reference: MotionReference | None = Field(default=None, description="joint trajectories to track: samples, "
                                              "a job's id, or a BVH clip {bvh, mapping, scale, interpolation}")
    end_effector: EndEffector | None = Field(default=None, description="cartesian: the point and its target")
    lqr: LqrWeights = Field(default_factory=LqrWeights, description="lqr: the cost the gains minimize")
    mismatch: Mismatch | None = Field(default=None, description="lqr: the simulated world differs from the designed "
                                                                "one (masses, pushes); the open-loop replay too")

    @field_validator("reference", mode="before", json_schema_input_type=MotionReference | MotionCapture | None)
    @classmethod
    def _from_bvh(cls, value: Any, info: ValidationInfo) -> Any:
        """A BVH clip becomes the reference's samples of the model's coordinates (the spec keeps those)."""
        if isinstance(value, dict) and "bvh" in value and (model := info.data.get("model")) is not None:
            clip = {k: v for k, v in value.items() if k != "interpolation"}
            times, coordinates = MotionCapture.model_validate(clip).coordinates(model)
            samples = {"times": times.tolist(), "coordinates": {n: v.tolist() for n, v in coordinates.items()}}
            return samples | ({"interpolation": value["interpolation"]} if "interpolation" in value else {})
        return value

    @model_validator(mode="after")
    def _consistent(self) -> Figure:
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


class TrackingScenario(BaseModel):
    """Objects follow invisible targets; the rules say how they keep together."""

    model_config = _STRICT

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
        check_rules(info.data.get("objects") or [], rules)
        return rules

    @model_validator(mode="after")
    def _replay_alone(self) -> TrackingScenario:
        if any(getattr(o, "controller", None) == "lqr" for o in self.objects) and \
                (len(self.objects) > 1 or self.coordination):
            raise ValueError("a figure with controller 'lqr' is replayed alone: no other objects and no "
                             "coordination rules beside it")
        return self

    @property
    def replayed(self) -> Any:
        """The figure an 'lqr' controller replays, if this scene is one."""
        first = self.objects[0]
        return first if getattr(first, "controller", None) == "lqr" else None


def check_figure(fig: Any) -> None:
    """A figure's controller has what it needs (raises ValueError naming what is missing)."""
    model = fig.model
    names = model.coordinate_names()
    unknown = sorted(set(fig.q0) - set(names)) + sorted(set(fig.joints or {}) - set(names)) + \
        sorted(set((fig.reference.coordinates or {}) if fig.reference else {}) - set(names))
    if unknown:
        raise ValueError(f"model '{fig.model.name}' has no coordinate(s) {unknown}; it has {names}")
    if fig.controller == "none":
        return
    if fig.controller == "lqr":
        check_replay(fig)
        return
    if fig.mismatch is not None:
        raise ValueError("mismatch is for controller 'lqr' (the others are not designed on a model to differ from)")
    if model.nq != model.nv:
        raise ValueError(f"model '{fig.model.name}' has ball or free joints; only controller 'none' can take it")
    driven = [a.joint for a in model.actuators]
    unactuated = [n for n in model.velocity_names() if driven.count(n) != 1]
    if unactuated:
        raise ValueError(f"controller '{fig.controller}' needs exactly one actuator on each coordinate; "
                         f"{unactuated} of model '{fig.model.name}' have none or several")
    if fig.controller == "cartesian":
        if fig.end_effector is None or fig.end_effector.target.size != 3:
            raise ValueError("controller 'cartesian' needs end_effector with a keyframed [x, y, z] target")
        if fig.end_effector.body not in [b.name for b in model.bodies]:
            raise ValueError(f"model '{fig.model.name}' has no body '{fig.end_effector.body}'")
    elif (fig.joints is None) == (fig.reference is None):
        raise ValueError(f"controller '{fig.controller}' tracks a joint reference: give joints or reference")
    for name, path in (fig.joints or {}).items():
        if path.size != 1:
            raise ValueError(f"the reference of '{name}' needs one value per keyframe, not {path.size}")


def check_replay(fig: Any) -> None:
    """An 'lqr' figure: a reference to replay, states the LQR can difference, actuators, known bodies."""
    model = fig.model
    if fig.reference is None:
        raise ValueError("controller 'lqr' replays a motion: give reference (samples, a job's id or a BVH clip)")
    if model.nq != model.nv:
        raise ValueError(f"model '{model.name}' has ball or free joints (quaternion coordinates); controller 'lqr' "
                         "takes planar, hinge and slide joints")
    if not model.actuators:
        raise ValueError(f"model '{model.name}' has no actuators: nothing for controller 'lqr' to drive")
    actuators = [a.name for a in model.actuators]
    unknown = sorted(set((fig.reference.torques or {}) if fig.reference.resolved else {}) - set(actuators))
    if unknown:
        raise ValueError(f"reference.torques: model '{model.name}' has no actuator(s) {unknown}; it has {actuators}")
    bodies = [b.name for b in model.bodies]
    for name in sorted(set(fig.mismatch.masses) | {p.body for p in fig.mismatch.pushes}) if fig.mismatch else ():
        if name not in bodies:
            raise ValueError(f"mismatch: model '{model.name}' has no body '{name}'; it has {bodies}")


def check_rules(objects: list[Any], rules: list[Any]) -> None:
    kinds = {o.name: o for o in objects}
    if len(kinds) != len(objects):
        raise ValueError("objects need distinct names")
    members: set[str] = set()
    for k, r in enumerate(rules):
        if r.type == "formation":
            leader = kinds.get(r.leader)
            if leader is None or leader.type != "particle" or leader.target is None:
                raise ValueError(f"rule {k}: the leader '{r.leader}' must be a particle with a target")
            for m in r.offsets:
                if m not in kinds or kinds[m].type != "particle" or kinds[m].target is not None:
                    raise ValueError(f"rule {k}: member '{m}' must be a particle without a target of its own")
            members |= set(r.offsets)
        elif r.type == "attach":
            for anchor in (r.a, r.b):
                obj = kinds.get(anchor.object)
                if obj is None:
                    raise ValueError(f"rule {k}: there is no object named '{anchor.object}'")
                if obj.type == "figure" and anchor.body not in [b.name for b in obj.model.bodies]:
                    raise ValueError(f"rule {k}: model '{obj.model.name}' of '{obj.name}' has no body '{anchor.body}'")
    lost = [o.name for o in objects if o.type == "particle" and o.target is None and o.name not in members]
    if lost:
        raise ValueError(f"particle(s) {lost} have no target and follow no leader: give a target or a formation")

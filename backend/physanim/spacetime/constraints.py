"""Named constraints of a spacetime problem, as a person declares them (units in each field).

Each declaration separates its structure (what is constrained, where, at which event) from its
values (targets, heights, coefficients): values become NLP parameters or bounds, so a solver
built once for a structure re-solves for new values without being rebuilt. `values()` lists a
declaration's parameters in a fixed order; `structure()` is everything else.

An event `at` is "start", "end", "<phase>.start", "<phase>.end", or a time in seconds (the
nearest knot, at the phases' given durations).

An `elastic` constraint may be violated at a cost (an exact l1 penalty, `Problem.elastic_weight`
per unit): the problem then always has a solution, and one that violates an elastic constraint
is reported as infeasible, with the violation by name, time and size. Used for what a person may
ask beyond reach: a target, torque limits.
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from physanim.models.components import components
from physanim.models.fields import COORDINATES, VELOCITIES

Axis = Literal["x", "y", "z"]
AXES: dict[str, int] = {"x": 0, "y": 1, "z": 2}
Event = Annotated[str, Field(min_length=1, max_length=80)] | Annotated[float, Field(ge=0.0, le=1e4)]
Finite = Annotated[float, Field(ge=-1e4, le=1e4)]
Offset = components("xyz", Finite)
Range = components(("lower", "upper"), Finite)


class Declared(BaseModel):
    """A declaration: strict about unknown fields and NaN; `name` names its constraint rows."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    VALUES: ClassVar[tuple[str, ...]] = ()  # fields whose numbers are parameters, not structure

    name: str | None = Field(default=None, max_length=80, description="name of the constraint in reports")

    def label(self) -> str:
        return self.name or self.type  # type: ignore[attr-defined]

    def values(self) -> list[float]:
        return []

    def structure(self) -> dict:
        data = self.model_dump(exclude=set(self.VALUES))
        for k in self.VALUES:  # which entries are given belongs to the structure; their numbers do not
            value = getattr(self, k)
            if isinstance(value, dict):
                data[k] = sorted(value)
        return data


class BodyPoint(BaseModel):
    """A point fixed in a body (offset in the body's frame, m)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    body: str
    point: Offset = Field(default=(0.0, 0.0, 0.0), description="in the body's frame (m)")

    def label(self) -> str:
        return self.body if self.point == (0.0, 0.0, 0.0) else f"{self.body}{list(self.point)}"


class PoseConstraint(Declared):
    """Generalized coordinates (rad or m) and velocities (rad/s or m/s) at an event."""

    VALUES: ClassVar[tuple[str, ...]] = ("q", "v")
    type: Literal["pose"]
    elastic: bool = Field(default=False, description="may be violated at a cost (then reported as infeasible)")
    at: Event
    q: dict[str, Finite] = Field(default_factory=dict, json_schema_extra=COORDINATES,
                                 description="coordinate name -> value (rad or m)")
    v: dict[str, Finite] = Field(default_factory=dict, json_schema_extra=VELOCITIES,
                                 description="velocity name -> value (rad/s or m/s)")

    def values(self) -> list[float]:
        return [self.q[k] for k in sorted(self.q)] + [self.v[k] for k in sorted(self.v)]


class PointConstraint(Declared):
    """Position (m) and/or velocity (m/s) in the world of a point fixed in a body, at an event."""

    VALUES: ClassVar[tuple[str, ...]] = ("position", "velocity")
    type: Literal["point"]
    elastic: bool = Field(default=False, description="may be violated at a cost (then reported as infeasible)")
    body: str
    point: Offset = Field(default=(0.0, 0.0, 0.0), description="the point in the body's frame (m)")
    at: Event
    position: dict[Axis, Finite] = Field(default_factory=dict, description="world axis -> coordinate (m)")
    velocity: dict[Axis, Finite] = Field(default_factory=dict, description="world axis -> velocity (m/s)")

    def values(self) -> list[float]:
        return [self.position[k] for k in sorted(self.position)] + [self.velocity[k] for k in sorted(self.velocity)]


class ComConstraint(Declared):
    """The centre of mass: position (m) and/or velocity (m/s) at an event."""

    VALUES: ClassVar[tuple[str, ...]] = ("position", "velocity")
    type: Literal["com"]
    elastic: bool = Field(default=False, description="may be violated at a cost (then reported as infeasible)")
    at: Event
    position: dict[Axis, Finite] = Field(default_factory=dict, description="world axis -> coordinate (m)")
    velocity: dict[Axis, Finite] = Field(default_factory=dict, description="world axis -> velocity (m/s)")

    def values(self) -> list[float]:
        return [self.position[k] for k in sorted(self.position)] + [self.velocity[k] for k in sorted(self.velocity)]


class JointLimits(Declared):
    """Coordinates within limits at every sample (bounds on the variables): the model's, or these."""

    VALUES: ClassVar[tuple[str, ...]] = ("limits",)
    type: Literal["joint_limits"]
    limits: dict[str, Range] | None = Field(
        default=None, description="coordinate -> [lower, upper] (rad or m); default: the model's joint limits")


class VelocityLimits(Declared):
    """|v| at most these speeds at every node (a motor's top speed): velocity name -> limit (rad/s or m/s)."""

    VALUES: ClassVar[tuple[str, ...]] = ("limits",)
    type: Literal["velocity_limits"]
    limits: dict[str, Annotated[float, Field(gt=0.0, le=1e4)]] = Field(json_schema_extra=VELOCITIES,
                                                                       description="velocity name -> max speed")

    def values(self) -> list[float]:
        return [self.limits[k] for k in sorted(self.limits)]


class TorqueLimits(Declared):
    """Actuator controls within limits at every sample (bounds): the model's, scaled, or these."""

    VALUES: ClassVar[tuple[str, ...]] = ("limits", "scale")
    type: Literal["torque_limits"]
    elastic: bool = Field(default=False, description="rows with a penalized overshoot instead of hard bounds")
    limits: dict[str, Range] | None = Field(
        default=None, description="actuator -> [lower, upper] (N m or N); default: the model's actuator limits")
    scale: float = Field(default=1.0, gt=0.0, le=1e3, description="factor on every limit (dimensionless)")

    @model_validator(mode="after")
    def _ordered(self) -> TorqueLimits:
        for name, (lo, hi) in (self.limits or {}).items():
            if lo > hi:
                raise ValueError(f"the lower limit of {name} ({lo}) is above its upper limit ({hi})")
        return self


class GroundClearance(Declared):
    """No ground penetration: these points at least `min_height` above y = 0 wherever they are not in contact."""

    VALUES: ClassVar[tuple[str, ...]] = ("min_height",)
    type: Literal["ground_clearance"]
    points: list[str] | None = Field(default=None, description="contact point names; default: all of the model's")
    bodies: list[BodyPoint] = Field(default_factory=list, max_length=64,
                                    description="more points, fixed in bodies, kept above the ground at every node")
    min_height: float = Field(default=0.0, ge=-0.05, le=100.0, description="clearance (m); a few millimetres "
                              "below zero for a motion that continues clips on a soft ground (their feet sink)")

    def values(self) -> list[float]:
        return [self.min_height]


class Obstacle(Declared):
    """A box on the floor from x_min to x_max, `height` tall, that these points pass over.

    Smooth: each point stays above height * s(x), with s a product of two logistic steps of
    width `smoothing`, about 1 over the box and 0 away from it.
    """

    VALUES: ClassVar[tuple[str, ...]] = ("x_min", "x_max", "height", "smoothing")
    type: Literal["obstacle"]
    x_min: Finite = Field(description="near edge (m)")
    x_max: Finite = Field(description="far edge (m)")
    height: float = Field(ge=0.0, le=100.0, description="height of the box (m)")
    points: list[str] | None = Field(default=None, description="contact point names; default: all of the model's")
    bodies: list[BodyPoint] = Field(default_factory=list, max_length=64, description="more points, fixed in bodies")
    smoothing: float = Field(default=0.005, gt=0.0, le=1.0, description="width of the logistic edges (m)")

    @model_validator(mode="after")
    def _ordered(self) -> Obstacle:
        if self.x_min >= self.x_max:
            raise ValueError(f"x_min ({self.x_min}) must be below x_max ({self.x_max})")
        return self

    def values(self) -> list[float]:
        return [self.x_min, self.x_max, self.height, self.smoothing]


class Periodic(Declared):
    """The motion ends where it started: q(end) - q(start) = offset for these coordinates, and velocities equal."""

    VALUES: ClassVar[tuple[str, ...]] = ("offsets",)
    type: Literal["periodic"]
    coordinates: list[str] | None = Field(default=None, description="default: all coordinates")
    velocities: bool = Field(default=True, description="also v(end) = v(start)")
    offsets: dict[str, Finite] = Field(default_factory=dict, json_schema_extra=COORDINATES,
                                       description="coordinate -> q(end) - q(start) (m or rad)")

    def values(self) -> list[float]:
        return [self.offsets.get(c, 0.0) for c in self.coordinates or []]


Constraint = Annotated[
    PoseConstraint | PointConstraint | ComConstraint | JointLimits | VelocityLimits | TorqueLimits | GroundClearance
    | Obstacle | Periodic,
    Field(discriminator="type"),
]

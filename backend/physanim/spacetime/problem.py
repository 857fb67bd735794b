"""A spacetime problem, declared once and apart from any transcription (Witkin & Kass 1988).

The model; a contact schedule of phases (stance, flight, stance, ...), each with its number of
time steps and a duration given or free within bounds; named constraints over the interval;
weighted objectives. A transcription (spacetime/transcription) turns it into an NLP.

Per solve, a problem gives its values: the named parameters (targets, heights, friction,
weights) and bounds (durations, joint and torque limits). Everything else is its structure,
hashed into `structure_key`: problems with equal keys share one built solver.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, model_validator

from physanim.models.schema import Model
from physanim.spacetime.constraints import (
    Constraint,
    GroundClearance,
    Obstacle,
    Periodic,
    PointConstraint,
    PoseConstraint,
    TorqueLimits,
)

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
ObjectiveKind = Literal["torque_squared", "mechanical_power", "torque_smoothness", "duration", "contact_force_squared"]


class Phase(BaseModel):
    """An interval of the contact schedule: which contact points are on the ground (none: flight)."""

    model_config = _STRICT

    name: str = Field(min_length=1, max_length=40, pattern=r"^[A-Za-z_][A-Za-z0-9_-]*$")
    contacts: list[str] = Field(default_factory=list, description="contact points held on the ground; [] is flight")
    steps: int = Field(ge=1, le=2000, description="time steps (intervals) in this phase")
    duration: float | None = Field(default=None, gt=0.0, le=1e3, description="s; None: free within the bounds")
    min_duration: float | None = Field(default=None, gt=0.0, le=1e3, description="s, for a free duration")
    max_duration: float | None = Field(default=None, gt=0.0, le=1e3, description="s, for a free duration")
    impact: bool = Field(default=True, description="touching down into this phase is a perfectly inelastic impact; "
                                                   "false: the points must arrive at rest (a soft landing)")

    @model_validator(mode="after")
    def _duration_given_or_bounded(self) -> Phase:
        if self.duration is None and (self.min_duration is None or self.max_duration is None):
            raise ValueError(f"phase {self.name}: give a duration, or min_duration and max_duration for a free one")
        if self.duration is None and self.min_duration > self.max_duration:  # type: ignore[operator]
            raise ValueError(f"phase {self.name}: min_duration is above max_duration")
        return self

    @property
    def free(self) -> bool:
        return self.duration is None

    def nominal_duration(self) -> float:
        """The given duration, or the middle of the bounds (initial guess of a free one)."""
        return self.duration if self.duration is not None else 0.5 * (self.min_duration + self.max_duration)  # type: ignore[operator]

    def bounds(self) -> tuple[float, float]:
        return (self.duration, self.duration) if self.duration is not None else (self.min_duration, self.max_duration)  # type: ignore[return-value]


class Objective(BaseModel):
    """One weighted term of the cost (each a time integral, so grids of any size compare).

    torque_squared: int |u|^2 dt ("as lazy as possible", N^2 m^2 s); mechanical_power:
    int sum_j (u_j qdot_j)^2 dt (W^2 s, smooth); torque_smoothness: int |du/dt|^2 dt;
    duration: the total time (s); contact_force_squared: int |f_contact|^2 dt (N^2 s).
    """

    model_config = _STRICT

    type: ObjectiveKind
    weight: float = Field(default=1.0, ge=0.0, le=1e8, description="weight of the term (dimensionless)")


@dataclass(frozen=True)
class NodeRef:
    """A knot of the schedule: knot `knot` (0..steps) of phase `phase`."""

    phase: int
    knot: int


class Problem(BaseModel):
    """The declared problem: model, schedule, constraints, objectives."""

    model_config = _STRICT

    model: Model
    phases: list[Phase] = Field(min_length=1, max_length=32)
    constraints: list[Constraint] = Field(default_factory=list, max_length=200)
    objectives: list[Objective] = Field(default_factory=lambda: [Objective(type="torque_squared")], max_length=16)
    friction: float | None = Field(default=None, ge=0.0, le=10.0,
                                   description="Coulomb coefficient of stance contacts; default: the model's ground")
    contact_margin: float = Field(
        default=0.0, ge=0.0, le=1e4, description="N: every held contact point pushes at least this hard, and its "
        "tangential force stays that far inside the friction cone (a margin for a replay on a soft floor: the "
        "optimum otherwise unloads a heel to nothing and pushes on the cone's edge)")
    elastic_weight: float = Field(default=1e3, gt=0.0, le=1e8,
                                  description="cost per unit of violation of an elastic constraint")
    contact_height: Literal["zero", "as_posed"] = Field(
        default="zero", description="zero: contact points touch down at height 0 (the first phase's at the start); "
        "as_posed: they are held, from touchdown, wherever the poses put them (the first phase's from the start "
        "state, with no height or rest rows): for motions that continue given clips, whose feet a soft ground "
        "let sink by millimetres")
    ground_give: float = Field(
        default=0.0, ge=0.0, le=0.01, description="m: how far a held contact point may sink or rise from where it "
        "was held (a soft ground's give), so that a foot standing tilted on two points may roll flat with both "
        "pushing; the control-point (bspline) transcription only, which holds contacts by position")

    mass_scales: dict[str, Annotated[float, Field(gt=0.0, le=100.0)]] = Field(
        default_factory=dict, max_length=64, description="body -> factor on its mass and inertia; a value of the "
        "problem, not of its structure: a re-solve with another factor starts warm from the last")

    _scaled: Model | None = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _names_exist(self) -> Problem:
        check_problem(self)
        return self

    # --- derived views -----------------------------------------------------------------------

    @property
    def mu(self) -> float:
        return self.model.ground.friction if self.friction is None else self.friction

    def phase_index(self, name: str) -> int:
        return next(i for i, p in enumerate(self.phases) if p.name == name)

    def resolve(self, at: str | float) -> NodeRef:
        """The knot of an event ("start", "end", "<phase>.start", "<phase>.end", or a time in s)."""
        if isinstance(at, str):
            if at == "start":
                return NodeRef(0, 0)
            if at == "end":
                return NodeRef(len(self.phases) - 1, self.phases[-1].steps)
            phase, _, where = at.rpartition(".")
            i = self.phase_index(phase)
            return NodeRef(i, 0 if where == "start" else self.phases[i].steps)
        best: tuple[float, int, int] | None = None
        t0 = 0.0
        for i, p in enumerate(self.phases):  # the nearest knot at the nominal durations; a phase's start wins ties
            h = p.nominal_duration() / p.steps
            for k in range(p.steps + (1 if i == len(self.phases) - 1 else 0)):
                d = abs(t0 + k * h - at)
                if best is None or d < best[0] - 1e-12:
                    best = (d, i, k)
            t0 += p.nominal_duration()
        assert best is not None
        return NodeRef(best[1], best[2])

    def nominal_times(self) -> list[float]:
        """Start time of each phase, and the end, at the nominal durations."""
        out = [0.0]
        for p in self.phases:
            out.append(out[-1] + p.nominal_duration())
        return out

    def parameter_values(self) -> dict[str, list[float]]:
        """The NLP's parameters by name (a transcription takes each block by its name): the friction
        coefficient, the objective weights, the elastic weight, the given phase durations, and each
        constraint's values ("constraints.<k>")."""
        values = {"friction": [self.mu], "weights": [o.weight for o in self.objectives],
                  "elastic_weight": [self.elastic_weight],
                  "durations": [p.duration for p in self.phases if not p.free],
                  "mass_scales": [self.mass_scales[b] for b in sorted(self.mass_scales)]}
        for k, c in enumerate(self.constraints):
            values[f"constraints.{k}"] = declared_values(self, c)
        return values

    def structure(self) -> dict:
        return {
            "model": self.model.model_dump(mode="json"),
            "phases": [{"name": p.name, "contacts": p.contacts, "steps": p.steps, "impact": p.impact, "free": p.free}
                       for p in self.phases],
            "constraints": [c.structure() | {"node": _node(self, c)} for c in self.constraints],
            "objectives": [o.type for o in self.objectives],
        } | ({"mass_scales": sorted(self.mass_scales)} if self.mass_scales else {}) | (
            {"contact_height": self.contact_height} if self.contact_height != "zero" else {}) | (
            {"ground_give": self.ground_give} if self.ground_give else {})  # a bound of compiled rows

    def scaled_model(self) -> Model:
        """The model with `mass_scales` applied: the figure the solved motion is of (for its replays and
        figures); the transcription keeps the model as given and scales each body's share of the dynamics."""
        if not self.mass_scales:
            return self.model
        if self._scaled is None:  # asked for by each replay and figure of a job: built once
            data = self.model.model_dump()
            for body in data["bodies"]:
                s = self.mass_scales.get(body["name"], 1.0)
                body["mass"], body["inertia"] = body["mass"] * s, [i * s for i in body["inertia"]]
            self._scaled = Model.model_validate(data)
        return self._scaled

    def structure_key(self, transcription: str) -> str:
        text = json.dumps({"problem": self.structure(), "transcription": transcription}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:24]


def torque_limits(problem: Problem, c: TorqueLimits) -> dict[str, tuple[float, float]]:
    """actuator -> (lower, upper) of a torque_limits declaration, scaled (N m or N)."""
    given = c.limits if c.limits is not None else {a.name: (a.lower, a.upper) for a in problem.model.actuators}
    return {name: (c.scale * lo, c.scale * hi) for name, (lo, hi) in given.items()}


def declared_values(problem: Problem, c: Constraint) -> list[float]:
    """A declaration's parameters; elastic torque limits are rows, so their limits are parameters too."""
    if isinstance(c, TorqueLimits) and c.elastic:
        return [v for name in sorted(torque_limits(problem, c)) for v in torque_limits(problem, c)[name]]
    return c.values()


def _node(problem: Problem, c: Constraint) -> list[int] | None:
    at = getattr(c, "at", None)
    if at is None:
        return None
    ref = problem.resolve(at)
    return [ref.phase, ref.knot]


def check_problem(problem: Problem) -> None:
    """Every name a declaration uses exists in the model or the schedule; defaults filled in."""
    model = problem.model
    contacts = [c.name for b in model.bodies for c in b.contacts]
    names = [p.name for p in problem.phases]
    if len(set(names)) != len(names):
        raise ValueError(f"phase names must differ: {names}")
    for p in problem.phases:
        unknown = set(p.contacts) - set(contacts)
        if unknown:
            raise ValueError(f"phase {p.name}: no contact points named {sorted(unknown)}; the model has {contacts}")
    coordinates, velocities = model.coordinate_names(), model.velocity_names()
    quaternions = {coordinates[i].removesuffix("_qw"): tuple(coordinates[i: i + 4])
                   for i in model.quaternion_starts()}
    in_quaternions = {n for names in quaternions.values() for n in names}
    bodies, actuators = [b.name for b in model.bodies], [a.name for a in model.actuators]
    _known("mass_scales", "body", problem.mass_scales, bodies)
    massless = sorted(b.name for b in model.bodies if b.massless and b.name in problem.mass_scales)
    if massless:
        raise ValueError(f"mass_scales: {massless} have no mass to scale")
    for k, c in enumerate(problem.constraints):
        where = f"constraints[{k}] ({c.type})"
        at = getattr(c, "at", None)
        if isinstance(at, str) and at not in ("start", "end"):
            phase, _, edge = at.rpartition(".")
            if phase not in names or edge not in ("start", "end"):
                raise ValueError(f"{where}: at '{at}' is not an event; use start, end, or <phase>.start/.end "
                                 f"with a phase of {names}")
        if isinstance(c, PoseConstraint):
            _known(where, "coordinate", c.q, coordinates)
            _known(where, "velocity", c.v, velocities)
            for joint, parts in quaternions.items():
                given = [n for n in parts if n in c.q]
                if given and len(given) < 4:
                    raise ValueError(f"{where}: the rotation {joint} is given by its whole quaternion "
                                     f"{list(parts)}; q names only {given}")
                if given and sum(c.q[n] ** 2 for n in parts) < 1e-18:
                    raise ValueError(f"{where}: q: the quaternion {joint} ({', '.join(parts)}) has zero length")
        if isinstance(c, PointConstraint):
            _known(where, "body", [c.body], bodies)
        if c.type == "com" and problem.mass_scales:
            raise ValueError(f"{where}: a centre-of-mass constraint with mass_scales is not supported (the centre "
                             "of mass would move with the factors); scale the model itself")
        if c.type == "joint_limits":
            _known(where, "coordinate", c.limits or {}, coordinates)
            curved = sorted(set(c.limits or {}) & in_quaternions)
            if curved:
                raise ValueError(f"{where}: a quaternion's components have no limits ({curved}); limit a "
                                 "rotation by the points it moves instead")
        if c.type == "velocity_limits":
            _known(where, "velocity", c.limits, velocities)
        if c.type == "torque_limits":
            _known(where, "actuator", c.limits or {}, actuators)
        if isinstance(c, (GroundClearance, Obstacle)):
            if c.points is None:
                c.points = list(contacts)
            _known(where, "contact point", c.points, contacts)
            _known(where, "body", [b.body for b in c.bodies], bodies)
        if isinstance(c, Periodic):
            if c.coordinates is None:
                c.coordinates = list(coordinates)
            _known(where, "coordinate", c.coordinates, coordinates)
            _known(where, "coordinate", c.offsets, c.coordinates)
            for joint, parts in quaternions.items():
                given = [n for n in parts if n in c.coordinates]
                if given and len(given) < 4:
                    raise ValueError(f"{where}: the rotation {joint} is periodic as a whole quaternion "
                                     f"{list(parts)}; coordinates names only {given}")
            if set(c.offsets) & in_quaternions:
                raise ValueError(f"{where}: a rotation has no offset ({sorted(set(c.offsets) & in_quaternions)})")


def _known(where: str, what: str, given: object, known: list[str]) -> None:
    unknown = sorted(set(given) - set(known))  # type: ignore[call-overload]
    if unknown:
        raise ValueError(f"{where}: no {what} named {unknown}; known: {known}")

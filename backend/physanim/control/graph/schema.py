"""A control graph as data: states with control laws, transitions with conditions, named parameters.

Every number of a law is a *value*: a number, or an expression (expressions.py) over sensors and
the graph's parameters. Names are checked where they are written, so an error names its field
(graph.states.2.transitions.0.condition): a transition's target against the graph's states, an
expression's names against the parameters, the sensors and (when the graph is validated inside a
task spec that names a model) the model's coordinates, contact points and bodies. Those come in
through `naming(...)`, a context set around validation, since pydantic validates a field without
seeing its siblings' raw data.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, replace
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, field_validator, model_validator

from physanim.control.graph.expressions import FUNCTIONS, Node, parse_condition, parse_number
from physanim.models.schema import Model

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
BUILTIN_NAMES = ("time", "t", "com_x", "com_y", "com_vx", "com_vy", "pi", "com_z", "com_vz", "facing",
                 "facing_rate")  # see sensors.py
SPATIAL_NAMES = ("com_z", "com_vz", "facing", "facing_rate")  # names of 3D models only
SPATIAL_FUNCTIONS = ("z", "vz", "pz", "pvz", "roll", "yaw", "roll_rate", "yaw_rate")  # sensors of 3D models only


@dataclass(frozen=True)
class Names:
    """What the names of a graph may refer to; None: not known here (not checked)."""

    states: tuple[str, ...] | None = None
    parameters: tuple[str, ...] | None = None  # and memories: the names an expression may read
    memory: tuple[str, ...] | None = None
    coordinate: tuple[str, ...] | None = None
    joint: tuple[str, ...] | None = None  # actuated coordinates
    point: tuple[str, ...] | None = None
    body: tuple[str, ...] | None = None
    ball: tuple[str, ...] | None = None  # actuated ball joints (all three axes)
    planar: tuple[str, ...] | None = None  # ("planar",) or ("spatial",): which sensors and laws apply
    parents: tuple[str, ...] | None = None  # "<joint>:<the body it hangs from>" per joint with a parent body


_UNKNOWN = Names()
_names: ContextVar[Names] = ContextVar("control_graph_names", default=_UNKNOWN)  # noqa: B039 (frozen)


def model_names(model: Model) -> Names:
    actuated = {a.joint for a in model.actuators}
    joints = [b.joint_name for b in model.bodies if b.joint_name in actuated and b.joint.nv == 1]
    axes = {(a.joint, a.dof) for a in model.actuators}
    balls = [b.joint_name for b in model.bodies if b.joint.type == "ball"
             and all((b.joint_name, k) in axes for k in range(3))]
    return Names(coordinate=tuple(model.coordinate_names()), joint=tuple(joints),
                 point=tuple(c.name for b in model.bodies for c in b.contacts),
                 body=tuple(b.name for b in model.bodies), ball=tuple(balls),
                 planar=("planar",) if model.planar else ("spatial",),
                 parents=tuple(f"{b.joint_name}:{b.parent}" for b in model.bodies if b.parent is not None))


@contextmanager
def naming(**known: tuple[str, ...] | None) -> Iterator[None]:
    """Validate inside: graph names (states, parameters) and model names (coordinate, joint, point, body)."""
    token = _names.set(replace(_names.get(), **{k: v for k, v in known.items() if v is not None}))
    try:
        yield
    finally:
        _names.reset(token)


def spatial_model() -> bool | None:
    """Whether the model the graph is validated for is 3D (None: not known here)."""
    planar = _names.get().planar
    return None if planar is None else planar == ("spatial",)


def _known(kind: str, name: str, column: int | None = None) -> None:
    known = getattr(_names.get(), kind)
    if known is not None and name not in known:
        where = f" at column {column}" if column is not None else ""
        what = {"joint": "an actuated joint", "point": "a contact point", "coordinate": "a coordinate",
                "body": "a body", "states": "a state", "ball": "an actuated ball joint"}[kind]
        balls = _names.get().ball or ()
        if kind == "joint" and name in balls:
            raise ValueError(f"{name!r}{where} is a ball joint (3 DOF): use a ball_pd law (or attitude_3d) for it; "
                             f"hinges and slides: {', '.join(known) or 'none'}")
        if kind == "ball" and name in (_names.get().joint or ()):
            raise ValueError(f"{name!r}{where} is a 1-DOF joint, not a ball joint: use a pd law for it; "
                             f"ball joints: {', '.join(known) or 'none (the model is planar or has none)'}")
        raise ValueError(f"{name!r}{where} is not {what} of this {'graph' if kind == 'states' else 'model'}; "
                         f"known: {', '.join(known) or 'none'}")


def check_names(node: Node) -> None:
    """Every function argument names a thing of its kind; every bare name is a parameter or a sensor."""
    spatial = spatial_model()
    if node.op == "call" and node.args and node.args[0].op == "ref":
        if spatial is False and node.value in SPATIAL_FUNCTIONS:
            raise ValueError(f"{node.value}() at column {node.column} is a sensor of 3D models; this model is planar")
        _known(FUNCTIONS[str(node.value)][2], str(node.args[0].value), node.args[0].column)
    if node.op == "name":
        if spatial is False and node.value in SPATIAL_NAMES:
            raise ValueError(f"{node.value!r} at column {node.column} is a sensor of 3D models; this model is planar")
        params = _names.get().parameters
        if params is not None and node.value not in params and node.value not in BUILTIN_NAMES:
            raise ValueError(f"unknown name {node.value!r} at column {node.column}; known: "
                             f"{', '.join([*params, *BUILTIN_NAMES])}")
    for a in node.args:
        check_names(a)


def _value(v: float | str) -> float | str:
    if isinstance(v, str):
        check_names(parse_number(v))
    return v


def _condition(v: str) -> str:
    check_names(parse_condition(v))
    return v


def _name_of(kind: str) -> Any:
    def check(name: str) -> str:
        _known(kind, name)
        return name
    return AfterValidator(check)


Value = Annotated[float | str, AfterValidator(_value)]
Condition = Annotated[str, Field(min_length=1, max_length=500), AfterValidator(_condition)]
Joint = Annotated[str, _name_of("joint")]
Point = Annotated[str, _name_of("point")]
BodyName = Annotated[str, _name_of("body")]
StateName = Annotated[str, _name_of("states")]


class Balance(BaseModel):
    """SIMBICON's balance feedback, added to a PD target: cd d + cv v, with d = com_x - x(reference)
    (the horizontal distance from the stance ankle to the centre of mass, m) and v = com_vx (m/s)."""

    model_config = _STRICT
    cd: Value = Field(default=0.0, description="gain on the distance d (rad/m)")
    cv: Value = Field(default=0.0, description="gain on the velocity v (rad s/m)")
    reference: BodyName = Field(description="the body whose frame origin d is measured from (the stance foot)")


class PD(BaseModel):
    """tau = kp (target - angle) - kd rate at an actuated joint; frame world: angle is the world pitch of the
    body the joint moves (planar figures), so a swing hip holds its thigh against the vertical."""

    model_config = _STRICT
    type: Literal["pd"]
    joint: Joint
    target: Value = Field(default=0.0, description="rad (m for a slider)")
    kp: Value = Field(default=300.0, description="N m/rad (N/m)")
    kd: Value = Field(default=30.0, description="N m s/rad (N s/m)")
    frame: Literal["joint", "world"] = "joint"
    balance: Balance | None = None


class Attitude(BaseModel):
    """A servo of a body's world pitch, tau_b = kp (target - pitch) - kd pitch_rate, applied through `joint`
    (whose parent is that body) as its reaction: tau_joint = -tau_b - the torques of `compensate`."""

    model_config = _STRICT
    type: Literal["attitude"]
    body: BodyName
    joint: Joint
    compensate: list[Joint] = Field(default_factory=list, description="other joints on the same body, e.g. "
                                    "the swing hip: their torques are taken off (SIMBICON's stance hip)")
    target: Value = Field(default=0.0, description="world pitch (rad)")
    kp: Value = Field(default=300.0, description="N m/rad")
    kd: Value = Field(default=30.0, description="N m s/rad")


class Thrust(BaseModel):
    """A force (or torque) straight at a joint: the hopper's leg thrust."""

    model_config = _STRICT
    type: Literal["thrust"]
    joint: Joint
    force: Value = Field(description="N (N m for a hinge)")


class FootPlacement(BaseModel):
    """Raibert's foot placement: put the foot x_f = v T_s / 2 + k (v - speed) ahead of the hip (v = com_vx),
    servoing the leg's world angle (from the hip to the foot) through `joint`."""

    model_config = _STRICT
    type: Literal["foot_placement"]
    joint: Joint
    foot: Point
    speed: Value = Field(default=0.0, description="commanded forward speed (m/s)")
    stance_time: Value = Field(default=0.2, description="T_s, the expected stance duration (s)")
    gain: Value = Field(default=0.05, description="k (s)")
    kp: Value = Field(default=100.0, description="N m/rad")
    kd: Value = Field(default=5.0, description="N m s/rad")


def _spatial_only(kind: str) -> None:
    if spatial_model() is False:
        article = "an" if kind[0] in "aeiou" else "a"
        raise ValueError(f"{article} {kind} law needs a 3D model (ball joints, a heading frame); this model is planar")


class BallTarget(BaseModel):
    """A ball joint's target as three angles (rad): R_d = Rz(sagittal) Rx(coronal) Ry(twist) in the frame
    (parent or heading). For a leg hanging along its body's -y: sagittal swings it forward (about z), coronal
    about x (toward -z, the model's left), twist turns it about its own long axis."""

    model_config = _STRICT
    sagittal: Value = 0.0
    coronal: Value = 0.0
    twist: Value = 0.0


class Balance3D(BaseModel):
    """SIMBICON's balance feedback in both planes, added to a ball_pd target: sagittal + cd d_x + cv v_x and
    coronal - (cd_coronal d_z + cv_coronal v_z), with d the centre of mass less the reference body's frame
    origin (the stance ankle) and v the centre of mass's velocity, both in the heading frame (x forward, z to the
    right). The coronal term is subtracted because a positive coronal angle swings a leg toward -z: with
    positive gains the swing foot goes where the centre of mass is going, in both planes."""

    model_config = _STRICT
    cd: Value = Field(default=0.0, description="sagittal gain on d_x (rad/m)")
    cv: Value = Field(default=0.0, description="sagittal gain on v_x (rad s/m)")
    cd_coronal: Value = Field(default=0.0, description="coronal gain on d_z (rad/m)")
    cv_coronal: Value = Field(default=0.0, description="coronal gain on v_z (rad s/m)")
    reference: BodyName = Field(description="the body whose frame origin d is measured from (the stance foot)")
    limit: Value = Field(default=1.0, description="each plane's feedback term clipped to +-limit (rad): a leg "
                         "swung far out lifts its foot off the floor instead of catching the fall")


BallJoint = Annotated[str, _name_of("ball")]


class BallPD(BaseModel):
    """A PD servo of a ball joint toward a rotation: tau = kp log(R^T R_d) - kd omega (child frame, the ball
    joint's generalized force), R the child body's rotation in the frame, omega its angular velocity relative
    to the frame. frame parent: R is the joint's own rotation, omega its velocity; frame heading: R_d is in the
    heading frame Ry(heading) (default the root body's current yaw; or the given desired yaw), so a swing hip
    holds its thigh against the vertical and the walking direction (SIMBICON)."""

    model_config = _STRICT
    type: Literal["ball_pd"]
    joint: BallJoint
    target: BallTarget = Field(default_factory=BallTarget)
    kp: Value = Field(default=300.0, description="N m/rad")
    kd: Value = Field(default=30.0, description="N m s/rad")
    frame: Literal["parent", "heading"] = "parent"
    heading: Value | None = Field(default=None, description="frame heading: the frame's yaw (rad, about y); "
                                  "default the root body's current yaw")
    balance: Balance3D | None = None

    @model_validator(mode="before")
    @classmethod
    def _spatial(cls, data: Any) -> Any:
        _spatial_only("ball_pd")
        return data


class Attitude3D(BaseModel):
    """A 3D servo of a body's orientation in the heading frame, tau_b = kp log(R_b^T R_d) - kd omega_b (world),
    applied through the ball `joint` (whose parent is that body) as its reaction: tau_joint = -tau_b - the torques
    of `compensate` (3-vectors; SIMBICON's stance hip: -tau_torso - tau_swing_hip). `heading` (a value, so a
    command can change it) is the desired yaw: the heading servo that turns the figure; without it the yaw is
    left free (the frame is the body's current heading)."""

    model_config = _STRICT
    type: Literal["attitude_3d"]
    body: BodyName
    joint: BallJoint
    compensate: list[str] = Field(default_factory=list, description="other joints on the same body (ball or 1-DOF), "
                                  "e.g. the swing hip and the waist: their torques are taken off")
    target: BallTarget = Field(default_factory=BallTarget, description="the body's lean in the heading frame")
    heading: Value | None = Field(default=None, description="desired yaw (rad, about y; 0 faces +x)")
    kp: Value = Field(default=300.0, description="N m/rad")
    kd: Value = Field(default=30.0, description="N m s/rad")

    @field_validator("compensate")
    @classmethod
    def _joints(cls, names: list[str]) -> list[str]:
        known = _names.get()
        if known.joint is not None and known.ball is not None:
            for n in names:
                if n not in known.joint and n not in known.ball:
                    raise ValueError(f"{n!r} is not an actuated joint of this model; known: "
                                     f"{', '.join([*known.ball, *known.joint])}")
        return names

    @model_validator(mode="before")
    @classmethod
    def _spatial(cls, data: Any) -> Any:
        _spatial_only("attitude_3d")
        return data

    @model_validator(mode="after")
    def _on_the_body(self) -> Attitude3D:
        """The joint and every compensated joint hang from `body`: their reactions are what it feels."""
        parents = _names.get().parents
        if parents is not None:
            parent = dict(p.split(":", 1) for p in parents)
            wrong = [j for j in [self.joint, *self.compensate] if parent.get(j) != self.body]
            if wrong:
                raise ValueError(f"{', '.join(map(repr, wrong))} {'does' if len(wrong) == 1 else 'do'} not hang from "
                                 f"{self.body!r}: an attitude_3d law acts on its body through joints whose parent it "
                                 f"is; joints on {self.body!r}: "
                                 f"{', '.join(j for j, b in parent.items() if b == self.body) or 'none'}")
        return self


class FootPlacement3D(BaseModel):
    """Raibert's foot placement in both directions through a ball hip (3D models): put the foot x_f = v_x T_s / 2
    + k (v_x - speed) ahead of the hip and z_f = width + v_z T_s / 2 + k (v_z - lateral_speed) to its right, v the
    centre of mass's velocity in the heading frame, by servoing the leg's angles (hip to foot, in the heading frame)
    to asin(x_f / L) forward and asin(z_f / L) sideways, and the thigh's yaw to the heading."""

    model_config = _STRICT
    type: Literal["foot_placement_3d"]
    joint: BallJoint
    foot: Point
    speed: Value = Field(default=0.0, description="commanded forward speed (m/s)")
    lateral_speed: Value = Field(default=0.0, description="commanded speed to the right (m/s)")
    width: Value = Field(default=0.0, description="the foot's offset to the right of the hip at rest (m)")
    stance_time: Value = Field(default=0.2, description="T_s, the expected stance duration (s)")
    gain: Value = Field(default=0.05, description="k (s)")
    kp: Value = Field(default=100.0, description="N m/rad")
    kd: Value = Field(default=5.0, description="N m s/rad")

    @model_validator(mode="before")
    @classmethod
    def _spatial(cls, data: Any) -> Any:
        _spatial_only("foot_placement_3d")
        return data


Law = Annotated[PD | Attitude | Thrust | FootPlacement | BallPD | Attitude3D | FootPlacement3D,
                Field(discriminator="type")]


class Transition(BaseModel):
    model_config = _STRICT
    to: StateName
    condition: Condition = Field(description="e.g. 'contact(foot)', 'time > 0.3', 'rate(leg) >= 0'")
    set: dict[str, Value] = Field(default_factory=dict, max_length=16, description="memories to set when this "
                                  "transition is taken, name -> value (e.g. {'stance_start': 't'})")

    @field_validator("set")
    @classmethod
    def _memories(cls, values: dict[str, float | str]) -> dict[str, float | str]:
        known = _names.get().memory
        if known is not None:
            unknown = [n for n in values if n not in known]
            if unknown:
                raise ValueError(f"{', '.join(map(repr, unknown))} not a memory of this graph; known: "
                                 f"{', '.join(known) or 'none (declare them in graph.memory)'}")
        return values


class State(BaseModel):
    model_config = _STRICT
    name: str = Field(min_length=1, max_length=64, pattern=r"^[A-Za-z_][A-Za-z_0-9]*$")
    laws: list[Law] = Field(default_factory=list, max_length=64, description="joints without a law are limp")
    transitions: list[Transition] = Field(default_factory=list, max_length=32, description="the first whose "
                                          "condition holds is taken")


class Graph(BaseModel):
    """States, one active at a time, each with its laws; the active state switches on its transitions."""

    model_config = _STRICT
    parameters: dict[str, float] = Field(default_factory=dict, description="named numbers the expressions use; "
                                         "with every number of a law, what `tune` can optimize")
    memory: dict[str, float] = Field(default_factory=dict, max_length=16, description="named values the "
                                     "transitions set (their `set`) and expressions read, with initial values; "
                                     "e.g. the last stance duration")
    initial: StateName | None = Field(default=None, description="the state at t = 0; default the first")
    states: list[State] = Field(min_length=1, max_length=64)

    @model_validator(mode="wrap")
    @classmethod
    def _with_own_names(cls, data: Any, handler: Any) -> Graph:
        """States and parameters of the raw data are known while the fields are validated."""
        states = parameters = memory = None
        if isinstance(data, dict):
            raw = data.get("states")
            if isinstance(raw, list):
                states = tuple(s["name"] for s in raw if isinstance(s, dict) and isinstance(s.get("name"), str))
            if isinstance(data.get("parameters"), dict):
                parameters = tuple(data["parameters"])
            elif "parameters" not in data:
                parameters = ()
            raw_memory = data.get("memory", {})
            memory = tuple(raw_memory) if isinstance(raw_memory, dict) else None
            parameters = None if parameters is None or memory is None else parameters + memory
        with naming(states=states, parameters=parameters, memory=memory):
            graph = handler(data)
        names = [s.name for s in graph.states]
        if len(set(names)) != len(names):
            raise ValueError(f"state names must be unique; got {names}")
        bad = [p for p in [*graph.parameters, *graph.memory] if p in BUILTIN_NAMES or p in FUNCTIONS]
        bad += [p for p in graph.memory if p in graph.parameters]
        if bad:
            raise ValueError(f"parameter and memory names {bad} are taken (by sensors, functions or each other)")
        return graph

    def state_index(self, name: str) -> int:
        return [s.name for s in self.states].index(name)

"""The model schema: a tree of rigid bodies joined by joints, with actuators and ground contact.

A model is data. Each body hangs from its parent (or the world) by exactly one joint; the
body's own frame sits at the joint and, at zero joint coordinates, coincides with the joint
frame `joint.position` / `joint.quaternion` given in the parent's frame (Featherstone's and
URDF's convention). The world is y up; planar figures live in the x-y plane and turn about z.

Joint coordinates (q) and velocities (v), per joint type:
- revolute: angle (rad) about `axis`; prismatic: displacement (m) along `axis`;
- fixed: none (the body is welded to its parent);
- planar: q = v-integral = [x, y, theta] of the body in its parent's x-y plane, v = their rates
  (so q' = v: planar models need no special integration);
- ball: q = unit quaternion [w, x, y, z] of the body in the joint frame, v = angular velocity in
  the body frame (rad/s);
- free: q = [x, y, z, qw, qx, qy, qz], the body's position (m) and orientation in the world;
  v = [vx, vy, vz, wx, wy, wz], the linear velocity of the body origin and the angular velocity,
  both in the body frame. Quaternion + body-frame twist: singularity free, the motion subspace is
  the identity (Featherstone's choice) and it is Pinocchio's free-flyer convention; MuJoCo's free
  joint differs only in giving the linear velocity in the world frame.

Mass: every body has positive mass unless it says `massless: true` (a pendulum's rod, a
connector); a massless body has zero mass and inertia, and needs a body with mass below it
when its joint moves (otherwise that joint would move nothing and the mass matrix is singular).
Inertia: about the centre of mass, in body axes; positive definite and physically realizable
(each principal moment at most the sum of the other two), or exactly zero for a point mass.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from physanim.models.components import components
from physanim.models.geometry import BodyDisplay, DisplayModel, Geometry

Name = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z_][A-Za-z0-9_.-]*$")]
Length = Annotated[float, Field(ge=-100.0, le=100.0)]
Position = components("xyz", Length)
Unit = Annotated[float, Field(ge=-1.0, le=1.0)]
Quaternion = components("wxyz", Unit)
Direction = components("xyz", Unit)
JointType = Literal["revolute", "prismatic", "fixed", "planar", "ball", "free"]

JOINT_NQ = {"revolute": 1, "prismatic": 1, "fixed": 0, "planar": 3, "ball": 4, "free": 7}
JOINT_NV = {"revolute": 1, "prismatic": 1, "fixed": 0, "planar": 3, "ball": 3, "free": 6}
# suffixes of the coordinate and velocity names of multi-DOF joints
Q_SUFFIXES = {"planar": ("x", "y", "theta"), "ball": ("qw", "qx", "qy", "qz"),
              "free": ("x", "y", "z", "qw", "qx", "qy", "qz")}
V_SUFFIXES = {"planar": ("x", "y", "theta"), "ball": ("wx", "wy", "wz"),
              "free": ("vx", "vy", "vz", "wx", "wy", "wz")}

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


def _unit(v: tuple[float, ...], what: str) -> tuple[float, ...]:
    n = float(np.linalg.norm(v))
    if n < 1e-9:
        raise ValueError(f"the {what} has zero length; give a direction")
    return tuple(float(x) / n for x in v)


class Joint(BaseModel):
    """How a body moves relative to its parent."""

    model_config = _STRICT

    name: Name | None = Field(default=None, description="unique joint name; defaults to the body's name")
    type: JointType
    position: Position = Field(default=(0.0, 0.0, 0.0), description="joint origin in the parent body's frame (m)")
    quaternion: Quaternion = Field(
        default=(1.0, 0.0, 0.0, 0.0),
        description="orientation of the joint frame in the parent frame [w, x, y, z]; normalized",
    )
    axis: Direction = Field(
        default=(0.0, 0.0, 1.0),
        description="revolute: rotation axis, prismatic: sliding direction, in the joint frame; normalized",
    )
    lower: float | None = Field(default=None, ge=-1e3, le=1e3, description="lower limit (rad or m), 1-DOF joints")
    upper: float | None = Field(default=None, ge=-1e3, le=1e3, description="upper limit (rad or m), 1-DOF joints")
    damping: float = Field(default=0.0, ge=0.0, le=1e5, description="viscous damping at each DOF (N m s/rad or N s/m)")
    stiffness: float = Field(default=0.0, ge=0.0, le=1e7, description="spring stiffness, 1-DOF joints (N m/rad or N/m)")
    rest: float = Field(default=0.0, ge=-1e3, le=1e3, description="spring rest position (rad or m)")

    @field_validator("quaternion")
    @classmethod
    def _normalize_quaternion(cls, q: tuple[float, ...]) -> tuple[float, ...]:
        return _unit(q, "joint quaternion")

    @field_validator("axis")
    @classmethod
    def _normalize_axis(cls, a: tuple[float, ...]) -> tuple[float, ...]:
        return _unit(a, "joint axis")

    @model_validator(mode="after")
    def _one_dof_extras(self) -> Joint:
        one_dof = self.type in ("revolute", "prismatic")
        if not one_dof and (self.lower is not None or self.upper is not None):
            raise ValueError(f"limits apply to revolute and prismatic joints only, not to a {self.type} joint")
        if not one_dof and self.stiffness > 0:
            raise ValueError(f"a spring (stiffness) applies to revolute and prismatic joints only, not to {self.type}")
        if self.lower is not None and self.upper is not None and self.lower > self.upper:
            raise ValueError(f"the lower limit {self.lower} is above the upper limit {self.upper}")
        moved = self.position != (0.0, 0.0, 0.0) or self.quaternion != (1.0, 0.0, 0.0, 0.0)
        if self.type in ("planar", "free") and moved:
            raise ValueError(f"a {self.type} joint places the body by its coordinates alone; "
                             "leave position and quaternion at their defaults")
        return self

    @property
    def nq(self) -> int:
        return JOINT_NQ[self.type]

    @property
    def nv(self) -> int:
        return JOINT_NV[self.type]


class ContactPoint(BaseModel):
    """A point of a body that can touch the ground (plane y = 0)."""

    model_config = _STRICT

    name: Name
    position: Position = Field(description="in the body frame (m)")


class Body(BaseModel):
    """A rigid body and the joint that attaches it to its parent."""

    model_config = _STRICT

    name: Name
    parent: Name | None = Field(default=None, description="parent body's name; none for a body attached to the world")
    joint: Joint
    massless: bool = Field(default=False, description="true for a body with no mass (a rod, a connector)")
    mass: float = Field(default=0.0, ge=0.0, le=1e4, validate_default=True, description="mass (kg)")
    com: Position = Field(default=(0.0, 0.0, 0.0), description="centre of mass in the body frame (m)")
    inertia: list[Annotated[float, Field(ge=-1e4, le=1e4)]] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0],
        min_length=3,
        max_length=6,
        description="about the centre of mass, body axes (kg m^2): [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]",
    )
    geometry: list[Geometry] = Field(default_factory=list, max_length=16, description="display shapes")
    contacts: list[ContactPoint] = Field(default_factory=list, max_length=16)

    @field_validator("mass")
    @classmethod
    def _mass(cls, mass: float, info: ValidationInfo) -> float:
        massless = info.data.get("massless", False)
        if massless and mass != 0.0:
            raise ValueError(f"a massless body has mass 0 kg, not {mass} kg; drop 'massless' or the mass")
        if not massless and mass <= 0.0:
            raise ValueError("a body needs a positive mass (kg); mark it 'massless: true' if it really has none")
        return mass

    @field_validator("inertia")
    @classmethod
    def _inertia(cls, inertia: list[float], info: ValidationInfo) -> list[float]:
        if len(inertia) not in (3, 6):
            raise ValueError("give the inertia as [Ixx, Iyy, Izz] or as [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg m^2)")
        matrix = inertia_matrix(inertia)
        if not np.any(matrix):
            return inertia  # a point mass (or a massless body)
        if info.data.get("massless", False):
            raise ValueError("a massless body has zero inertia")
        moments = np.linalg.eigvalsh(matrix)
        if moments[0] <= 0.0:
            raise ValueError(
                f"the inertia is not positive definite (principal moments {np.round(moments, 9).tolist()} kg m^2); "
                "use all zeros for a point mass"
            )
        if moments[2] > moments[0] + moments[1] + 1e-9 * moments[2]:
            raise ValueError(
                f"no rigid body has these principal moments {np.round(moments, 9).tolist()} kg m^2: "
                "each must be at most the sum of the other two"
            )
        return inertia

    @property
    def joint_name(self) -> str:
        return self.joint.name or self.name


class Actuator(BaseModel):
    """A motor on one degree of freedom: joint force = gear * clip(control, lower, upper)."""

    model_config = _STRICT

    name: Name
    joint: Name = Field(description="name of the joint it drives")
    dof: int = Field(default=0, ge=0, le=5, description="which DOF of a multi-DOF joint (0 for revolute and prismatic)")
    gear: float = Field(default=1.0, ge=-1e3, le=1e3, description="joint force per unit of control (dimensionless)")
    lower: float = Field(default=-1e3, ge=-1e6, le=0.0, description="lowest control (N m or N, before the gear)")
    upper: float = Field(default=1e3, ge=0.0, le=1e6, description="highest control (N m or N, before the gear)")

    @field_validator("gear")
    @classmethod
    def _gear(cls, gear: float) -> float:
        if gear == 0.0:
            raise ValueError("a gear of 0 makes the actuator do nothing")
        return gear


class GroundContact(BaseModel):
    """The ground plane y = 0 used in simulation: a spring-damper pushing up, smoothed Coulomb friction."""

    model_config = _STRICT

    stiffness: float = Field(default=2e4, gt=0.0, le=1e8, description="normal stiffness per contact point (N/m)")
    damping: float = Field(default=300.0, ge=0.0, le=1e6, description="normal damping per contact point (N s/m)")
    friction: float = Field(default=0.8, ge=0.0, le=5.0, description="Coulomb friction coefficient (dimensionless)")
    slip_velocity: float = Field(
        default=0.01, gt=0.0, le=1.0,
        description="slip speed that smooths Coulomb friction: |f_t| = mu f_n / sqrt(2) there (m/s)",
    )


class Model(BaseModel):
    """An articulated figure: bodies, their joints, actuators, gravity and ground contact."""

    model_config = _STRICT

    name: Name
    description: str = Field(default="", max_length=2000)
    planar: bool = Field(default=False, description="the figure moves in the x-y plane only (display and tasks use it)")
    gravity: Position = Field(default=(0.0, -9.81, 0.0), description="gravitational acceleration (m/s^2), y up")
    bodies: list[Body] = Field(min_length=1, max_length=64)
    actuators: list[Actuator] = Field(default_factory=list, max_length=64)
    ground: GroundContact = Field(default_factory=GroundContact)

    @model_validator(mode="after")
    def _check_tree(self) -> Model:
        from physanim.models.checks import check_model

        check_model(self)
        return self

    # --- derived views (not fields) ---------------------------------------------------------

    def body(self, name: str) -> Body:
        return next(b for b in self.bodies if b.name == name)

    @property
    def nq(self) -> int:
        return sum(b.joint.nq for b in self.bodies)

    @property
    def nv(self) -> int:
        return sum(b.joint.nv for b in self.bodies)

    @property
    def nu(self) -> int:
        return len(self.actuators)

    def coordinate_names(self) -> list[str]:
        """Names of q in order: a 1-DOF joint's name, or joint_suffix for multi-DOF joints."""
        return _dof_names(self, Q_SUFFIXES)

    def velocity_names(self) -> list[str]:
        """Names of v (and of generalized forces) in order."""
        return _dof_names(self, V_SUFFIXES)

    def quaternion_starts(self) -> list[int]:
        """q indices where a quaternion [w, x, y, z] starts (ball and free joints), in order."""
        out, iq = [], 0
        for b in self.bodies:
            if b.joint.type in ("ball", "free"):
                out.append(iq + (3 if b.joint.type == "free" else 0))
            iq += b.joint.nq
        return out

    def neutral_configuration(self) -> np.ndarray:
        """q with every coordinate zero and every quaternion the identity."""
        q = np.zeros(self.nq)
        q[self.quaternion_starts()] = 1.0
        return q

    def display(self) -> DisplayModel:
        return DisplayModel(name=self.name, bodies=[BodyDisplay(name=b.name, geometry=b.geometry) for b in self.bodies])


def _dof_names(model: Model, suffixes: dict[str, tuple[str, ...]]) -> list[str]:
    names: list[str] = []
    for b in model.bodies:
        j = b.joint
        if j.type in suffixes:
            names += [f"{b.joint_name}_{s}" for s in suffixes[j.type]]
        elif j.nv:
            names.append(b.joint_name)
    return names


def inertia_matrix(inertia: list[float]) -> np.ndarray:
    """3x3 rotational inertia from [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]."""
    xx, yy, zz = inertia[:3]
    xy, xz, yz = inertia[3:] if len(inertia) == 6 else (0.0, 0.0, 0.0)
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)

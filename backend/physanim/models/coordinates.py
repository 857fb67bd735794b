"""A model's coordinates and velocities declared one by one: what each is, its unit and its range.

The names are `Model.coordinate_names()` / `velocity_names()`, in their order. Each entry says what a
person editing a state needs to know without reading the model: the joint it belongs to, whether it
is an angle, a length or a quaternion component, its unit, the range a value is expected in (the
joint's own limits where the model states them, else a conventional range: a turn either way for an
angle, the figure's reach for a length, a brisk speed for a rate; [-1, 1] for a quaternion component)
and its neutral value (a quaternion's w is 1). The studio draws its coordinate fields and sliders from
this (GET /api/models/{name}/coordinates), so it never rebuilds the names itself.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, Field

from physanim.models.schema import Q_SUFFIXES, V_SUFFIXES, Model

Kind = Literal["angle", "length", "quaternion"]
ANGLE = math.pi  # rad: a turn either way
LENGTH = 2.0  # m: a figure's reach
SPEED = 10.0  # m/s or rad/s: brisk


class Coordinate(BaseModel):
    name: str
    joint: str = Field(description="the joint it belongs to")
    kind: Kind = Field(description="angle, length, or a component of a unit quaternion [w, x, y, z]")
    unit: str = Field(description="rad, m, rad/s, m/s; '' for a quaternion component")
    lower: float = Field(description="the low end of its range")
    upper: float = Field(description="the high end of its range")
    limited: bool = Field(description="the range is the joint's own limits (false: a conventional range)")
    neutral: float = Field(description="its value in the neutral configuration (a quaternion's w: 1)")


class ModelCoordinates(BaseModel):
    model: str
    coordinates: list[Coordinate] = Field(description="q, in order")
    velocities: list[Coordinate] = Field(description="v (and the generalized forces), in order")


def _kind(joint_type: str, suffix: str) -> Kind:
    if joint_type == "revolute":
        return "angle"
    if joint_type == "prismatic":
        return "length"
    if suffix in ("qw", "qx", "qy", "qz"):
        return "quaternion"
    return "angle" if suffix == "theta" or suffix.startswith("w") else "length"


def _entries(model: Model, rate: bool) -> list[Coordinate]:
    suffixes = V_SUFFIXES if rate else Q_SUFFIXES
    out: list[Coordinate] = []
    for b in model.bodies:
        j = b.joint
        dofs = [(f"{b.joint_name}_{s}", s) for s in suffixes[j.type]] if j.type in suffixes else \
            [(b.joint_name, "")] if j.nv else []
        for name, suffix in dofs:
            kind = _kind(j.type, suffix)
            limited = not suffix and not rate and j.lower is not None and j.upper is not None and j.upper > j.lower
            if limited:
                lower, upper = float(j.lower), float(j.upper)
            elif kind == "quaternion":
                lower, upper = -1.0, 1.0
            else:
                reach = SPEED if rate else ANGLE if kind == "angle" else LENGTH
                lower, upper = -reach, reach
            unit = "" if kind == "quaternion" else ("rad" if kind == "angle" else "m") + ("/s" if rate else "")
            out.append(Coordinate(name=name, joint=b.joint_name, kind=kind, unit=unit, lower=lower, upper=upper,
                                  limited=limited, neutral=1.0 if suffix == "qw" else 0.0))
    return out


def coordinates(model: Model) -> ModelCoordinates:
    """Every coordinate and velocity of the model, declared."""
    return ModelCoordinates(model=model.name, coordinates=_entries(model, False), velocities=_entries(model, True))

"""Display geometry: what the page draws for a body. It carries no physics.

Shapes follow three.js conventions so the page maps them one to one: a capsule or a cylinder
lies along the body's local y axis; `size` is [radius] for a sphere, [x, y, z] full extents for
a box, [radius, length] for a capsule (length of the straight part) and a cylinder.
"""

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from physanim.models.components import components

Vector3 = components("xyz")
Quaternion = components("wxyz")


class Geometry(BaseModel):
    """One visual shape attached to a body, posed in the body's frame."""

    model_config = ConfigDict(allow_inf_nan=False, extra="forbid")

    type: Literal["sphere", "box", "capsule", "cylinder"]
    size: list[float] = Field(
        min_length=1, max_length=3, description="sphere [r]; box [x, y, z]; capsule/cylinder [r, length] (m)"
    )
    position: Vector3 = Field(default=(0.0, 0.0, 0.0), description="offset in the body frame (m)")
    quaternion: Quaternion = Field(default=(1.0, 0.0, 0.0, 0.0), description="rotation in the body frame [w, x, y, z]")
    color: str = Field(default="#8aa4c8", pattern=r"^#[0-9a-fA-F]{6}$")


class BodyDisplay(BaseModel):
    """The shapes of one body, as the page needs them."""

    name: str
    geometry: list[Geometry]


class DisplayModel(BaseModel):
    """A model reduced to what a player needs to draw it: names and shapes, no dynamics."""

    name: str
    bodies: list[BodyDisplay]

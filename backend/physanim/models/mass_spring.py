"""The mass-spring body: point masses joined by spring-damper (Voigt) units, some of them muscles, and the
surface the water pushes on. Tu & Terzopoulos's artificial fish (1994) is one; an eel is another.

A body is data, like an articulated model:
- nodes: point masses (name, rest position in m, mass in kg, gamma, the viscous damping of the node
  against still surroundings, N s/m: the paper's m x'' + gamma x' + sum f_ij = f_water, and buoyancy, the
  net upward force on the node in water, N: a fish is neutrally buoyant, its forces summing to zero, but
  lighter above than below, which rights it when it rolls or pitches);
- springs: units between two nodes, pulling along their axis with stiffness (N/m) and damping (N s/m)
  towards a rest length (default: the nodes' rest distance);
- muscles: springs that contract: activation a in [0, 1] sets the rest length to l0 (1 - contraction a);
  each may name its segment, side and level (top or bottom), which is what a swim controller drives;
- faces: triangles and quadrilaterals of the body's surface, corners counter-clockwise seen from outside
  (so the right-hand normal points out); the water pushes each face, and the page draws them (a quad's
  vector area is half the cross product of its diagonals: exact for a planar quad, and it treats both
  of its triangulations alike, which a pair of triangles would not);
- head: the node the body swims towards (its heading is from the centre of mass to the head).
The world is y up, as for every model; a fish swims along +x at rest, its back up.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, PlainSerializer, model_validator

from physanim import cache
from physanim.models.checks import FieldErrors
from physanim.models.components import components

Name = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z_][A-Za-z0-9_.-]*$")]
Length = Annotated[float, Field(ge=-100.0, le=100.0)]
Point = components("xyz", Length)
_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
_PACKAGE = "physanim.models.bodies"
MIN_LENGTH = 1e-4  # m: a spring shorter than this has no axis


class Node(BaseModel):
    model_config = _STRICT

    name: Name
    position: Point = Field(description="rest position in the world (m)")
    mass: float = Field(gt=0.0, le=1e4, description="kg")
    damping: float = Field(default=0.0, ge=0.0, le=1e4, description="gamma: viscous damping against still "
                                                                     "surroundings (N s/m)")
    buoyancy: float = Field(default=0.0, ge=-1e4, le=1e4, description="net upward force on this node in water: "
                                                                      "its share of buoyancy less its weight (N)")


class Spring(BaseModel):
    model_config = _STRICT

    name: Name
    a: Name = Field(description="a node's name")
    b: Name = Field(description="a node's name")
    stiffness: float = Field(gt=0.0, le=1e7, description="N/m")
    damping: float = Field(default=0.0, ge=0.0, le=1e5, description="along the axis (N s/m)")
    rest_length: float | None = Field(default=None, gt=0.0, le=100.0,
                                      description="m; default: the nodes' distance at rest")


class Muscle(BaseModel):
    model_config = _STRICT

    name: Name
    spring: Name = Field(description="the spring that contracts")
    contraction: float = Field(default=0.3, gt=0.0, le=0.9,
                               description="rest length at full activation, as a fraction less than at rest")
    segment: Name | None = Field(default=None, description="the body segment it bends (a swim controller drives "
                                                           "a segment's muscles on one side together)")
    side: Literal["left", "right"] | None = Field(default=None, description="the side of the body it pulls")
    level: Literal["top", "bottom"] | None = Field(default=None, description="above or below the body's midline "
                                                                             "(a pitch command drives them apart)")


class Face(BaseModel):
    model_config = _STRICT

    nodes: list[Name] = Field(min_length=3, max_length=4, description="3 or 4 corners, counter-clockwise seen "
                                                                      "from outside")


class MassSpringBody(BaseModel):
    """Point masses, spring-damper units (some of them muscles) and a surface. See the module's docstring."""

    model_config = _STRICT

    name: Name
    description: str = Field(default="", max_length=2000)
    nodes: list[Node] = Field(min_length=2, max_length=400)
    springs: list[Spring] = Field(min_length=1, max_length=2000)
    muscles: list[Muscle] = Field(default_factory=list, max_length=200)
    faces: list[Face] = Field(default_factory=list, max_length=2000)
    head: Name = Field(description="the node it swims towards")

    @model_validator(mode="after")
    def _names_resolve(self) -> MassSpringBody:
        check_body(self)
        return self

    # -- index maps (the plant and the Motion read these, never the names) --------------------------
    def node_index(self) -> dict[str, int]:
        return {n.name: i for i, n in enumerate(self.nodes)}

    def rest_positions(self) -> np.ndarray:
        """(n_nodes, 3) m."""
        return np.array([n.position for n in self.nodes], dtype=float)

    def masses(self) -> np.ndarray:
        return np.array([n.mass for n in self.nodes], dtype=float)

    def spring_ends(self) -> np.ndarray:
        """(n_springs, 2) node indices."""
        index = self.node_index()
        return np.array([(index[s.a], index[s.b]) for s in self.springs], dtype=int)

    def rest_lengths(self) -> np.ndarray:
        x, ends = self.rest_positions(), self.spring_ends()
        natural = np.linalg.norm(x[ends[:, 1]] - x[ends[:, 0]], axis=1)
        return np.array([s.rest_length if s.rest_length is not None else natural[k]
                         for k, s in enumerate(self.springs)])

    def muscle_springs(self) -> np.ndarray:
        """The spring index of each muscle, in the order of `muscles` (the order of the controls)."""
        index = {s.name: k for k, s in enumerate(self.springs)}
        return np.array([index[m.spring] for m in self.muscles], dtype=int)

    def face_nodes(self) -> list[list[int]]:
        """Each face's node indices (3 or 4)."""
        index = self.node_index()
        return [[index[name] for name in f.nodes] for f in self.faces]

    def triangles(self) -> list[tuple[int, int, int]]:
        """The surface as triangles (a quad split along its first diagonal), for drawing."""
        out: list[tuple[int, int, int]] = []
        for f in self.face_nodes():
            out += [(f[0], f[1], f[2])] + ([(f[0], f[2], f[3])] if len(f) == 4 else [])
        return out

    def segments(self) -> list[str]:
        """The muscle segments, head to tail (in the order their muscles first appear)."""
        return list(dict.fromkeys(m.segment for m in self.muscles if m.segment is not None))

    def yaw(self, nodes: np.ndarray) -> np.ndarray:
        """Heading (rad, positive to the left: about +y, +x turns towards -z) of node positions (n, n_nodes, 3),
        unwrapped: the direction of the body's long axis in the horizontal plane (the major axis of its
        mass-weighted nodes, pointing to the head's side). The head alone swings with every tail beat;
        the whole body's axis swings much less."""
        nodes = np.asarray(nodes, dtype=float)
        m = self.masses()
        com = (nodes * m[None, :, None]).sum(axis=1) / m.sum()
        d = nodes - com[:, None, :]
        cxx = (m * d[..., 0] ** 2).sum(axis=1)
        czz = (m * d[..., 2] ** 2).sum(axis=1)
        cxz = (m * d[..., 0] * d[..., 2]).sum(axis=1)
        theta = 0.5 * np.arctan2(2 * cxz, cxx - czz)
        axis = np.stack([np.cos(theta), np.sin(theta)], axis=1)  # (x, z)
        head = d[:, self.node_index()[self.head]][:, [0, 2]]
        axis *= np.where((axis * head).sum(axis=1) < 0, -1.0, 1.0)[:, None]
        return np.unwrap(np.arctan2(-axis[:, 1], axis[:, 0]))

    @property
    def length(self) -> float:
        """Body length (m): the rest extent along the swimming axis x."""
        x = self.rest_positions()[:, 0]
        return float(x.max() - x.min())


def check_body(body: MassSpringBody) -> None:
    """Names unique and resolvable; springs with an axis; each muscle a spring, at most once."""
    errors = FieldErrors()
    index: dict[str, int] = {}
    for i, node in enumerate(body.nodes):
        if node.name in index:
            errors.add(("nodes", i, "name"), node.name, "duplicate_name", f"node name '{node.name}' is used twice")
        index.setdefault(node.name, i)
    positions = np.array([n.position for n in body.nodes], dtype=float)
    springs: dict[str, int] = {}
    for k, spring in enumerate(body.springs):
        if spring.name in springs:
            errors.add(("springs", k, "name"), spring.name, "duplicate_name",
                       f"spring name '{spring.name}' is used twice")
        springs.setdefault(spring.name, k)
        ends = []
        for end in ("a", "b"):
            name = getattr(spring, end)
            if name not in index:
                errors.add(("springs", k, end), name, "unknown_node",
                           f"spring '{spring.name}' joins '{name}', which is not a node of this body")
            else:
                ends.append(index[name])
        if len(ends) == 2:
            if ends[0] == ends[1]:
                errors.add(("springs", k, "b"), spring.b, "same_node", f"spring '{spring.name}' joins a node to itself")
            elif np.linalg.norm(positions[ends[0]] - positions[ends[1]]) < MIN_LENGTH:
                errors.add(("springs", k), spring.name, "no_axis",
                           f"spring '{spring.name}' joins two nodes at the same rest position: it has no axis")
    used: set[str] = set()
    for m, muscle in enumerate(body.muscles):
        if muscle.spring not in springs:
            errors.add(("muscles", m, "spring"), muscle.spring, "not_a_spring",
                       f"muscle '{muscle.name}' names '{muscle.spring}', which is not a spring of this body")
        elif (muscle.segment is None) != (muscle.side is None):
            errors.add(("muscles", m, "side" if muscle.side is None else "segment"), muscle.name, "half_placed",
                       f"muscle '{muscle.name}' names a segment or a side but not both: give both or neither")
        elif muscle.spring in used:
            errors.add(("muscles", m, "spring"), muscle.spring, "duplicate_muscle",
                       f"spring '{muscle.spring}' is already a muscle")
        used.add(muscle.spring)
    for f, face in enumerate(body.faces):
        for c, name in enumerate(face.nodes):
            if name not in index:
                errors.add(("faces", f, "nodes", c), name, "unknown_node", f"face corner '{name}' is not a node")
        corners = [index[n] for n in face.nodes if n in index]
        if len(set(corners)) < len(face.nodes) and len(corners) == len(face.nodes):
            errors.add(("faces", f, "nodes"), list(face.nodes), "repeated_corner", "a face names a node twice")
        elif len(corners) == len(face.nodes) and np.linalg.norm(vector_area(positions[corners])) < 1e-8:
            errors.add(("faces", f, "nodes"), list(face.nodes), "degenerate_face",
                       "the face's corners lie on one line at rest: it has no area")
    if body.head not in index:
        errors.add(("head",), body.head, "unknown_node", f"head '{body.head}' is not a node of this body")
    errors.raise_if_any("MassSpringBody")


def vector_area(p: np.ndarray) -> np.ndarray:
    """Area times unit normal of a triangle or a quadrilateral (corners p, 3 or 4 rows, counter-clockwise)."""
    if len(p) == 3:
        return 0.5 * np.cross(p[1] - p[0], p[2] - p[0])
    return 0.5 * np.cross(p[2] - p[0], p[3] - p[1])


class UnknownBodyError(LookupError):
    """No built-in mass-spring body has this name."""

    def __init__(self, name: str):
        super().__init__(f"there is no built-in mass-spring body named '{name}'; known: {', '.join(list_bodies())}")
        self.name = name


def list_bodies() -> list[str]:
    return sorted(f.name.removesuffix(".json") for f in resources.files(_PACKAGE).iterdir() if f.name.endswith(".json"))


def load_body(name: str) -> MassSpringBody:
    """The built-in body `name`, validated (a fresh copy)."""
    return _load(name).model_copy(deep=True)


@cache.cached("models.bodies", size=16)
def _load(name: str) -> MassSpringBody:
    if name not in list_bodies():
        raise UnknownBodyError(name)
    return MassSpringBody.model_validate(json.loads(resources.files(_PACKAGE).joinpath(f"{name}.json").read_text()))


def _resolve_body(value: Any) -> Any:
    """A built-in body's name becomes that body; anything else is validated as an inline body."""
    if isinstance(value, str):
        if value not in list_bodies():
            known = ", ".join(list_bodies())
            raise ValueError(f"there is no built-in mass-spring body named '{value}'; known: {known} "
                             "(or give a whole body inline)")
        return load_body(value)
    return value


def _body_as_given(body: MassSpringBody) -> Any:
    """A built-in body left as it is serializes back to its name, so stored specs stay short."""
    if body.name in list_bodies() and body == _load(body.name):
        return body.name
    return body.model_dump(mode="json")


BodyRef = Annotated[MassSpringBody, BeforeValidator(_resolve_body, json_schema_input_type=str | MassSpringBody),
                    PlainSerializer(_body_as_given, return_type=str | dict)]

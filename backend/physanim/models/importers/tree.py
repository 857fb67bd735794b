"""A file's kinematic tree as the importers read it, and its translation into a physanim Model.

Both formats are read into `FileBody`s: a body placed in its parent's frame at the file's zero,
with zero or more joints in order (MuJoCo composes a body's joints one after another, each about
an anchor in the body frame; a URDF link has one). The translation:

- the basis of every frame is turned by `up` (frames.py), so the figure stands in physanim's y up;
- a body with no joint is welded (fixed); one joint becomes that joint; k > 1 joints become a chain
  of k - 1 massless bodies named `<body>.<joint>` and the body itself, each with one joint, which is
  MuJoCo's composition exactly;
- a physanim body's frame sits at its (last) joint's anchor, so body-local positions (centre of
  mass, shapes, children, contact points) are shifted by that anchor;
- physanim's coordinate is the file's minus its zero (`ref`, `qpos0`);
- a root body that slides along x and y and then turns about z (physanim's own export of a planar
  joint, MuJoCo's suite's rootx, rootz, rooty) becomes a planar joint, its coordinates measured from
  the world's origin and, where an axis runs against physanim's, with the opposite sign.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from pydantic import ValidationError

from physanim.models.geometry import Geometry
from physanim.models.importers.frames import quaternion, rotation
from physanim.models.mjcf import POINT_MASS_INERTIA
from physanim.models.schema import Actuator, Body, ContactPoint, Joint, Model

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*$")
MAX_SHAPES = 16
MAX_CONTACTS = 16
MAX_GEAR, MAX_CONTROL = 1e3, 1e6  # schema.Actuator's bounds


@dataclass
class FileJoint:
    name: str
    type: Literal["hinge", "slide", "ball", "free"]
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    anchor: np.ndarray = field(default_factory=lambda: np.zeros(3))  # in the body frame
    zero: float = 0.0  # the file's coordinate at which the body sits at its given pose
    lower: float | None = None  # file coordinates
    upper: float | None = None
    damping: float = 0.0
    stiffness: float = 0.0
    springref: float = 0.0  # file coordinates


@dataclass
class FileShape:
    """A display shape in physanim's conventions (geometry.py), posed in the file body's frame."""

    type: Literal["sphere", "box", "capsule", "cylinder"]
    size: list[float]
    position: np.ndarray
    quat: np.ndarray
    color: str = "#8aa4c8"


@dataclass
class FileBody:
    name: str
    parent: str | None
    position: np.ndarray  # in the parent's frame
    quat: np.ndarray
    joints: list[FileJoint] = field(default_factory=list)
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # about the com, body axes
    shapes: list[FileShape] = field(default_factory=list)
    markers: list[tuple[str, np.ndarray]] = field(default_factory=list)  # named contact points
    feet: list[np.ndarray] = field(default_factory=list)  # points that could touch a floor (lowest points)
    foot_shapes: list[FileShape] = field(default_factory=list)  # colliding shapes, for the lowest points


@dataclass
class FileActuator:
    name: str
    joint: str  # the file's joint name
    dof: int
    gear: float
    lower: float
    upper: float


@dataclass
class Translated:
    model: Model
    coordinates: dict[str, str]  # the file's joint name -> physanim's joint (1-DOF: coordinate) name
    zeros: dict[str, float]  # the file's joint name -> its zero (physanim q = sign * (file q - zero))
    signs: dict[str, float] = field(default_factory=dict)  # the file's joint name -> +-1 (planar pieces); else 1


def safe_name(raw: str | None, fallback: str, taken: set[str], warnings: list[str]) -> str:
    """A name physanim accepts (schema.Name), unique among `taken`; renaming is reported."""
    name = raw or fallback
    fixed = re.sub(r"[^A-Za-z0-9_.-]", "_", name)[:60]
    if not _NAME.match(fixed):
        fixed = f"_{fixed}"[:60]
    base, k = fixed, 1
    while fixed in taken:
        k += 1
        fixed = f"{base}_{k}"
    if raw and fixed != raw:
        warnings.append(f"'{raw}' is renamed '{fixed}' (names are letters, digits, _ . -, unique)")
    taken.add(fixed)
    return fixed


def _conj(up: np.ndarray, quat: np.ndarray) -> tuple[float, float, float, float]:
    return tuple(float(x) for x in quaternion(up @ rotation(quat) @ up.T))


def _vec(up: np.ndarray, x: np.ndarray) -> tuple[float, float, float]:
    return tuple(float(c) for c in up @ np.asarray(x, dtype=float))


def translate(name: str, description: str, bodies: list[FileBody], actuators: list[FileActuator],
              gravity: np.ndarray, up: np.ndarray, warnings: list[str],
              contacts: dict[str, list[list[float]]] | None = None) -> Translated:
    """The physanim Model of a file's tree (bodies parents first). Raises pydantic's ValidationError when the
    result breaks the schema (too many bodies, an unrealizable inertia...)."""
    shift: dict[str, np.ndarray] = {}  # file body -> its physanim frame's origin in the file body frame
    out: list[Body] = []
    coordinates: dict[str, str] = {}
    zeros: dict[str, float] = {}
    signs: dict[str, float] = {}
    for fb in bodies:
        parent_shift = shift.get(fb.parent, np.zeros(3)) if fb.parent else np.zeros(3)
        chain = _joints(fb, parent_shift, up, coordinates, zeros, signs, warnings)
        anchor = fb.joints[-1].anchor if fb.joints and fb.joints[-1].type != "free" else np.zeros(3)
        shift[fb.name] = anchor
        parent = fb.parent
        for body_name, joint in chain[:-1]:
            out.append(Body(name=body_name, parent=parent, joint=joint, massless=True))
            parent = body_name

        def local(x: np.ndarray, anchor: np.ndarray = anchor) -> tuple[float, float, float]:
            return _vec(up, np.asarray(x) - anchor)  # the file body's frame -> physanim's

        massless = fb.mass <= 0.0
        inertia = up @ fb.inertia @ up.T
        if np.linalg.eigvalsh(inertia)[-1] <= POINT_MASS_INERTIA * (1 + 1e-6):
            inertia = np.zeros((3, 3))  # physanim's export writes a point mass so
        shapes = [Geometry(type=s.type, size=s.size, position=local(s.position), quaternion=_conj(up, s.quat),
                           color=s.color) for s in fb.shapes]
        if len(shapes) > MAX_SHAPES:
            warnings.append(f"body '{fb.name}' has {len(shapes)} shapes; the first {MAX_SHAPES} are shown")
        out.append(Body(
            name=fb.name, parent=parent, joint=chain[-1][1], massless=massless,
            mass=0.0 if massless else fb.mass, com=local(fb.com),
            inertia=[0.0] * 3 if massless else [inertia[0, 0], inertia[1, 1], inertia[2, 2],
                                                 inertia[0, 1], inertia[0, 2], inertia[1, 2]],
            geometry=shapes[:MAX_SHAPES],
        ))
    _place_contacts(out, bodies, shift, up, contacts, warnings)
    joint_of = {fj.name: (b.name, fj) for b in bodies for fj in b.joints}
    acts = []
    for a in actuators:
        ours = coordinates.get(a.joint)
        body_joint = next((b.joint_name for b in out if b.joint_name == ours), None)
        if body_joint is None:  # a planar joint's piece: its coordinate name is <joint>_x|_y|_theta
            body_joint, suffix = ours.rsplit("_", 1)
            dof = ("x", "y", "theta").index(suffix)
        else:
            dof = a.dof
        kind = joint_of[a.joint][1].type
        if kind == "free" and dof < 3:
            warnings.append(f"actuator '{a.name}' pushes a free joint along a world axis; physanim's free joint "
                            "takes body-frame forces: left out")
            continue
        gear = a.gear * signs.get(a.joint, 1.0)  # a planar piece's coordinate may run against the file's
        if kind in ("ball", "free"):  # a torque about the file body's axis k is one about up's column k
            first = 3 if kind == "free" else 0
            column = up[:, dof - first]
            m = int(np.argmax(np.abs(column)))
            if abs(abs(column[m]) - 1.0) > 1e-12:
                warnings.append(f"actuator '{a.name}' turns about an axis that is not one of physanim's body axes: "
                                "left out")
                continue
            dof, gear = first + m, gear * float(np.sign(column[m]))
        lower, upper = a.lower, a.upper
        if abs(gear) > MAX_GEAR:  # the same force, with the gear within physanim's bounds and the control wider
            scale = abs(gear) / MAX_GEAR
            gear, lower, upper = gear / scale, lower * scale, upper * scale
        if lower < -MAX_CONTROL or upper > MAX_CONTROL:
            warnings.append(f"actuator '{a.name}': its control range is clipped to +-{MAX_CONTROL:g}")
            lower, upper = max(lower, -MAX_CONTROL), min(upper, MAX_CONTROL)
        acts.append(Actuator(name=a.name, joint=body_joint, dof=dof, gear=gear, lower=lower, upper=upper))
    fields = dict(name=name, description=description[:2000], gravity=_vec(up, gravity), bodies=out, actuators=acts)
    try:  # planar when every joint keeps the figure in the x-y plane (the schema's own check decides)
        model = Model(planar=True, **fields)
    except ValidationError:
        model = Model(planar=False, **fields)
    return Translated(model, coordinates, zeros, signs)


def _joints(fb: FileBody, parent_shift: np.ndarray, up: np.ndarray, coordinates: dict[str, str],
            zeros: dict[str, float], signs: dict[str, float], warnings: list[str]) -> list[tuple[str, Joint]]:
    """(body name, joint) for each physanim body the file body becomes, the file body itself last."""
    origin = np.asarray(fb.position, dtype=float) - parent_shift
    if not fb.joints:
        return [(fb.name, Joint(name=fb.name, type="fixed", position=_vec(up, origin), quaternion=_conj(up, fb.quat)))]
    if fb.joints[0].type == "free":
        if len(fb.joints) > 1 or fb.parent is not None:
            raise ValueError(f"body '{fb.name}': a free joint must be the only joint of a body attached to the world")
        j = fb.joints[0]
        coordinates[j.name] = j.name
        pose = _vec(up, origin)
        if np.linalg.norm(pose) > 1e-9 or abs(abs(fb.quat[0]) - 1) > 1e-12:
            warnings.append(f"free joint '{j.name}' starts at the origin, upright; the file puts body '{fb.name}' "
                            f"at {[round(x, 4) for x in pose]} (physanim's axes): give it in q0 "
                            f"({j.name}_x, {j.name}_y, {j.name}_z, {j.name}_qw..)")
        return [(fb.name, Joint(name=j.name, type="free", damping=j.damping))]
    planar = _as_planar(fb, origin, up)
    if planar is not None:
        joint, pieces = planar
        for j, (suffix, sign, zero) in zip(fb.joints, pieces, strict=True):
            coordinates[j.name] = f"{joint.name}_{suffix}"
            zeros[j.name], signs[j.name] = zero, sign
        start = {f"{joint.name}_{suffix}": round(-sign * (zero - j.zero), 4) + 0.0
                 for j, (suffix, sign, zero) in zip(fb.joints, pieces, strict=True) if suffix != "theta"}
        if any(start.values()):
            warnings.append(f"planar joint '{joint.name}' measures from the world's origin; the file starts body "
                            f"'{fb.name}' at {start}: give that in q0")
        return [(fb.name, joint)]
    out, previous = [], np.zeros(3)
    for k, j in enumerate(fb.joints):
        if j.type == "free":
            raise ValueError(f"body '{fb.name}': a free joint must be the only joint of its body")
        if k == 0:
            position, quat = origin + rotation(fb.quat) @ j.anchor, fb.quat
        else:
            position, quat = j.anchor - previous, np.array([1.0, 0.0, 0.0, 0.0])
        previous = j.anchor
        one_dof = j.type in ("hinge", "slide")
        joint = Joint(
            name=j.name, type={"hinge": "revolute", "slide": "prismatic", "ball": "ball"}[j.type],
            position=_vec(up, position), quaternion=_conj(up, quat),
            axis=_vec(up, j.axis) if one_dof else (0.0, 0.0, 1.0), damping=j.damping,
            lower=None if j.lower is None or not one_dof else j.lower - j.zero,
            upper=None if j.upper is None or not one_dof else j.upper - j.zero,
            stiffness=j.stiffness if one_dof else 0.0, rest=j.springref - j.zero if one_dof else 0.0,
        )
        if not one_dof and (j.stiffness or j.lower is not None):
            warnings.append(f"ball joint '{j.name}': its spring and limits are not carried over")
        coordinates[j.name] = j.name
        zeros[j.name] = j.zero if one_dof else 0.0
        last = k == len(fb.joints) - 1
        out.append((fb.name if last else f"{fb.name}.{j.name}", joint))
    return out


def _as_planar(fb: FileBody, origin: np.ndarray, up: np.ndarray) -> tuple[Joint, list[tuple[str, float, float]]] | None:
    """physanim's planar joint for a root body that slides along x and y and then turns about z (after the turn
    `up`), unlimited and springless: physanim's own export (`<j>_x, <j>_y, <j>_theta` at the origin) and MuJoCo's
    suite (cheetah, hopper, walker: rootx, rootz, rooty). Also, per file joint, its coordinate's suffix, sign and
    zero (physanim's coordinate = sign * (the file's - zero): a slide's zero takes the body's start in the plane)."""
    js = fb.joints
    if fb.parent is not None or sorted(j.type for j in js[:2]) != ["slide", "slide"] or len(js) != 3 \
            or js[2].type != "hinge" or not np.array_equal(fb.quat, [1.0, 0.0, 0.0, 0.0]):
        return None
    if any(j.lower is not None or j.upper is not None or j.stiffness for j in js) or len({j.damping for j in js}) != 1:
        return None
    start = up @ (origin + js[2].anchor)  # the hinge's anchor: where physanim's planar body frame sits
    if abs(start[2]) > 1e-12:
        return None
    pieces: list[tuple[str, float, float]] = []
    for j in js:
        axis = up @ j.axis
        k = int(np.argmax(np.abs(axis)))
        sign = float(np.sign(axis[k]))
        if abs(abs(axis[k]) - 1.0) > 1e-12 or k != (2 if j.type == "hinge" else k) or (j.type == "slide" and k == 2):
            return None
        offset = 0.0 if j.type == "hinge" else float(start[k])
        pieces.append((("x", "y", "theta")[k], sign, j.zero - sign * offset))
    if sorted(p[0] for p in pieces) != ["theta", "x", "y"]:
        return None
    names = {p[0]: j.name for p, j in zip(pieces, js, strict=True)}
    stem = names["x"][:-2] if names["x"].endswith("_x") else fb.name
    if names != {s: f"{stem}_{s}" for s in ("x", "y", "theta")}:
        stem = fb.name
    return Joint(name=stem, type="planar", damping=js[0].damping), pieces


def _place_contacts(out: list[Body], bodies: list[FileBody], shift: dict[str, np.ndarray], up: np.ndarray,
                    given: dict[str, list[list[float]]] | None, warnings: list[str]) -> None:
    """Contact points: those the request names (physanim body frames), else the file's marker spheres, else the
    lowest points of the colliding shapes of leaf bodies."""
    by_name = {b.name: b for b in out}
    if given is not None:
        for body, points in given.items():
            if body not in by_name:
                raise ValueError(f"contacts name a body '{body}' that the model does not have; "
                                 f"bodies: {', '.join(by_name)}")
            by_name[body].contacts = [ContactPoint(name=f"{body}_c{k}", position=tuple(p))
                                      for k, p in enumerate(points)]
        return
    marked = any(fb.markers for fb in bodies)
    taken: set[str] = set()
    for fb in bodies:
        local = [(n, p) for n, p in fb.markers] if marked else \
            [(f"{fb.name}_foot{k}", p) for k, p in enumerate(fb.feet)]
        points = []
        for n, p in local[:MAX_CONTACTS]:
            points.append(ContactPoint(name=safe_name(n, n, taken, warnings),
                                       position=_vec(up, np.asarray(p) - shift[fb.name])))
        by_name[fb.name].contacts = points
    if not marked and any(fb.feet for fb in bodies):
        named = [b.name for b in out if b.contacts]
        warnings.append(f"contact points at the lowest points of the colliding shapes of {', '.join(named)} "
                        "(give `contacts` to choose others)")


def lowest_points(shape: FileShape, down: np.ndarray) -> list[np.ndarray]:
    """The points of a shape lowest along `down` (body frame): a sphere's bottom, a capsule's lower end(s), a
    box's lowest corners; ends or corners within 1 mm of the lowest all count (a foot lying flat)."""
    R = rotation(shape.quat)
    if shape.type == "sphere":
        return [shape.position + shape.size[0] * down]
    if shape.type in ("capsule", "cylinder"):
        r, half = shape.size[0], shape.size[1] / 2
        axis = R[:, 1]
        ends = [shape.position + s * half * axis + (r * down if shape.type == "capsule" else 0) for s in (1, -1)]
    else:
        half = np.asarray(shape.size) / 2
        ends = [shape.position + R @ (half * np.array([sx, sy, sz]))
                for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]
    depth = [float(e @ down) for e in ends]
    return [e for e, h in zip(ends, depth, strict=True) if h >= max(depth) - 1e-3]

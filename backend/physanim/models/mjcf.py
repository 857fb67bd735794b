"""Export a model as MJCF, MuJoCo's XML format, for use elsewhere and as the tests' bridge to MuJoCo.

The dynamics come over exactly: body frames, masses, centres of mass, inertias, joint axes,
damping and springs. Joint mapping: revolute -> hinge, prismatic -> slide, fixed -> no joint
(welded body), planar -> slide x, slide y, hinge z named <joint>_x, <joint>_y, <joint>_theta,
ball -> ball, free -> free. MuJoCo's free joint takes the linear velocity in the world frame
where physanim takes it in the body frame; everything else has the same coordinates.

Display shapes become geoms that collide with nothing; each contact point becomes a small
sphere that collides with the ground plane y = 0 only. A point mass gets an inertia of
1e-12 kg m^2 about each axis, since MuJoCo rejects a zero one. MuJoCo's ground is its own soft
constraint model, not physanim's spring-damper, so contact motions differ between the two.
"""

from __future__ import annotations

import math
from xml.etree import ElementTree as ET

import numpy as np

from physanim.models.geometry import Geometry
from physanim.models.schema import Body, Model, inertia_matrix

POINT_MASS_INERTIA = 1e-12  # kg m^2
_Z_TO_Y = (math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0)  # MuJoCo's capsules and planes use z where we use y


def _num(*values: float) -> str:
    return " ".join(repr(float(v)) for v in values)


def _qmul(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float, float]:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def to_mjcf(model: Model, *, timestep: float = 0.001) -> str:
    """The model as an MJCF document (a string), gravity and ground included."""
    root = ET.Element("mujoco", model=model.name)
    ET.SubElement(root, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    ET.SubElement(root, "option", gravity=_num(*model.gravity), timestep=_num(timestep))
    default = ET.SubElement(root, "default")
    ET.SubElement(default, "geom", contype="0", conaffinity="0")
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "geom", name="ground", type="plane", size="0 0 1", quat=_num(*_Z_TO_Y),
                  contype="0", conaffinity="1", friction=_num(model.ground.friction, 0.005, 0.0001))
    children: dict[str | None, list[Body]] = {}
    for b in model.bodies:
        children.setdefault(b.parent, []).append(b)

    def add_body(parent: ET.Element, body: Body) -> None:
        j = body.joint
        element = ET.SubElement(parent, "body", name=body.name, pos=_num(*j.position), quat=_num(*j.quaternion))
        _add_joints(element, body)
        if not body.massless:
            ET.SubElement(element, "inertial", pos=_num(*body.com), mass=_num(body.mass),
                          fullinertia=_num(*_full_inertia(body.inertia)))
        for k, shape in enumerate(body.geometry):
            _add_geom(element, f"{body.name}_geom{k}", shape)
        for c in body.contacts:
            ET.SubElement(element, "geom", name=c.name, type="sphere", size="0.005", pos=_num(*c.position),
                          contype="1", conaffinity="0")
        for child in children.get(body.name, []):
            add_body(element, child)

    for body in children.get(None, []):
        add_body(world, body)
    if model.actuators:
        actuators = ET.SubElement(root, "actuator")
        joints = {b.joint_name: b.joint for b in model.bodies}
        for a in model.actuators:
            kind = joints[a.joint].type
            target, gear = a.joint, [0.0] * 6
            if kind == "planar":
                target = f"{a.joint}_{('x', 'y', 'theta')[a.dof]}"
                gear[0] = a.gear
            else:
                gear[a.dof] = a.gear
            ET.SubElement(actuators, "motor", name=a.name, joint=target, gear=_num(*gear),
                          ctrlrange=_num(a.lower, a.upper))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"


def _add_joints(element: ET.Element, body: Body) -> None:
    j, name = body.joint, body.joint_name
    damping = _num(j.damping)
    if j.type in ("revolute", "prismatic"):
        attrs = {"name": name, "type": "hinge" if j.type == "revolute" else "slide", "axis": _num(*j.axis),
                 "damping": damping, "stiffness": _num(j.stiffness), "springref": _num(j.rest)}
        if j.lower is not None or j.upper is not None:
            attrs["range"] = _num(-1e3 if j.lower is None else j.lower, 1e3 if j.upper is None else j.upper)
        ET.SubElement(element, "joint", attrs)
    elif j.type == "planar":
        ET.SubElement(element, "joint", name=f"{name}_x", type="slide", axis="1 0 0", damping=damping)
        ET.SubElement(element, "joint", name=f"{name}_y", type="slide", axis="0 1 0", damping=damping)
        ET.SubElement(element, "joint", name=f"{name}_theta", type="hinge", axis="0 0 1", damping=damping)
    elif j.type in ("ball", "free"):
        ET.SubElement(element, "joint", name=name, type=j.type, damping=damping)


def _full_inertia(inertia: list[float]) -> tuple[float, ...]:
    m = inertia_matrix(inertia)
    if not m.any():  # MuJoCo refuses a point mass; 1e-12 kg m^2 is far below anything it could change
        m = np.eye(3) * POINT_MASS_INERTIA
    return (m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[0, 2], m[1, 2])


def _add_geom(element: ET.Element, name: str, shape: Geometry) -> None:
    attrs = {"name": name, "pos": _num(*shape.position), "rgba": _rgba(shape.color)}
    quat = tuple(shape.quaternion)
    if shape.type == "sphere":
        attrs.update(type="sphere", size=_num(shape.size[0]))
    elif shape.type == "box":
        attrs.update(type="box", size=_num(*(0.5 * s for s in shape.size)))
    else:
        radius, length = (shape.size + [0.0])[:2]
        attrs.update(type=shape.type, size=_num(radius, 0.5 * length))
        quat = _qmul(quat, _Z_TO_Y)
    attrs["quat"] = _num(*quat)
    ET.SubElement(element, "geom", attrs)


def _rgba(color: str) -> str:
    r, g, b = (int(color[i:i + 2], 16) / 255 for i in (1, 3, 5))
    return _num(round(r, 4), round(g, 4), round(b, 4), 1.0)

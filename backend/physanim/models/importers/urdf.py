"""URDF in: yourdfpy reads the file, this module reads its robot into the importers' tree (tree.py).

A link's frame is its joint's frame (URDF's and physanim's convention), so each joint becomes one
physanim joint at the child link's origin: revolute and continuous -> revolute, prismatic ->
prismatic, fixed -> fixed, floating -> free (a child of the root link, which must then be a
massless link standing for the world), planar -> slide, slide, hinge (a massless chain). The root
link is welded to the world. URDF has no actuators: each moving joint gets a motor `<joint>_motor`
whose control range is the joint's effort limit (N m or N; +-1000 without one). Mimic joints,
dry friction, safety controllers, transmissions and Gazebo tags do not carry over.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import yourdfpy
from lxml import etree

from physanim.models.importers.frames import Y_FROM_Z, Z_TO_Y, Y, qmul, quaternion
from physanim.models.importers.tree import (
    FileActuator,
    FileBody,
    FileJoint,
    FileShape,
    Translated,
    lowest_points,
    safe_name,
    translate,
)

URDF_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
GRAVITY = np.array([0.0, 0.0, -9.81])  # URDF says none; ROS's convention is z up


class UrdfError(ValueError):
    """The URDF cannot be used; the message names the element."""


def _line(text: str, tag: str, name: str) -> str:
    """'line N' of the element <tag name=...> (lxml keeps source lines; yourdfpy's objects do not)."""
    root = etree.fromstring(text.encode())
    found = [e for e in root.iter(tag) if e.get("name") == name]
    return f"line {found[0].sourceline}" if found else "the file"


def read_urdf(text: str, *, name: str | None = None, contacts: dict[str, list[list[float]]] | None = None,
              path: Path | None = None) -> tuple[Translated, list[str], np.ndarray]:
    """The physanim model of a URDF document, the warnings, and the turn `up` applied to its frames."""
    for joint in etree.fromstring(text.encode()).iter("joint"):  # yourdfpy takes any type; name the element here
        if joint.getparent() is not None and joint.getparent().tag == "robot" and joint.get("type") not in URDF_TYPES:
            raise UrdfError(f"{_line(text, 'joint', joint.get('name'))}: <joint name='{joint.get('name')}'> has type "
                            f"'{joint.get('type')}'; URDF's types are {', '.join(URDF_TYPES)}")
    try:
        robot = yourdfpy.URDF.load(io.BytesIO(text.encode()), build_scene_graph=False, load_meshes=False,
                                   build_collision_scene_graph=False, load_collision_meshes=False).robot
    except Exception as error:  # yourdfpy raises KeyError / AttributeError for missing parts
        raise UrdfError(f"yourdfpy could not read the URDF: {error!r}") from None
    warnings: list[str] = []
    up = Z_TO_Y.copy()
    links = {link.name: link for link in robot.links}
    child_joint = {j.child: j for j in robot.joints}
    unknown = [f"joint '{j.name}' names a link '{n}' that is not in the file" for j in robot.joints
               for n in (j.parent, j.child) if n not in links]
    if unknown:
        raise UrdfError("; ".join(unknown))
    roots = [n for n in links if n not in child_joint]
    if len(roots) != 1:
        raise UrdfError(f"a URDF is a tree with one root link; this one has {len(roots)}: {', '.join(roots)}")
    taken: set[str] = set()
    names = {n: safe_name(n, "link", taken, warnings) for n in links}
    joint_names = {j.name: safe_name(j.name, "joint", set(), warnings) for j in robot.joints}
    colors = {m.name: m.color.rgba for m in robot.materials if m.name and m.color is not None}
    order, world_pose = _parents_first(roots[0], robot.joints)
    has_children = {j.parent for j in robot.joints}
    bodies: list[FileBody] = []
    actuators: list[FileActuator] = []
    world_link = roots[0] if _massless(links[roots[0]]) and any(
        child_joint[c].type == "floating" for c in links if c in child_joint) else None
    for link_name in order:
        link = links[link_name]
        joint = child_joint.get(link_name)
        if link_name == world_link:
            continue
        origin = np.eye(4) if joint is None or joint.origin is None else joint.origin
        parent = None if joint is None or joint.parent == world_link else names[joint.parent]
        fb = FileBody(name=names[link_name], parent=parent, position=origin[:3, 3].copy(),
                      quat=quaternion(origin[:3, :3]))
        if joint is not None:
            fb.joints = _joints(joint, joint_names[joint.name], parent, warnings)
            if joint.type in ("revolute", "continuous", "prismatic"):
                effort = joint.limit.effort if joint.limit is not None and joint.limit.effort else None
                bound = float(effort) if effort else 1e3
                actuators.append(FileActuator(f"{joint_names[joint.name]}_motor", joint_names[joint.name], 0, 1.0,
                                              -bound, bound))
        if link.inertial is not None and link.inertial.mass:
            o = link.inertial.origin if link.inertial.origin is not None else np.eye(4)
            fb.mass, fb.com = float(link.inertial.mass), o[:3, 3].copy()
            fb.inertia = o[:3, :3] @ np.asarray(link.inertial.inertia, dtype=float) @ o[:3, :3].T
        down = world_pose[link_name][:3, :3].T @ (up.T @ -Y)
        for v in link.visuals:
            shape = _shape(v.geometry, v.origin, _rgba(v.material, colors), path, f"{link_name} visual", warnings)
            if shape is not None:
                fb.shapes.append(shape)
        if link_name not in has_children:
            for c in link.collisions:
                shape = _shape(c.geometry, c.origin, None, path, None, [])
                if shape is not None:
                    fb.feet += lowest_points(shape, down)
        bodies.append(fb)
    _notes(robot, warnings)
    model_name = safe_name(name or robot.name, "imported", set(), [])
    translated = translate(model_name, f"imported from URDF ({len(bodies)} links)", bodies, actuators, GRAVITY, up,
                           warnings, contacts)
    return translated, warnings, up


def _massless(link: yourdfpy.Link) -> bool:
    return link.inertial is None or not link.inertial.mass


def _parents_first(root: str, joints: list[yourdfpy.Joint]) -> tuple[list[str], dict[str, np.ndarray]]:
    """Links parents first, and each link's pose in the file's world at zero joint values."""
    below: dict[str, list[yourdfpy.Joint]] = {}
    for j in joints:
        below.setdefault(j.parent, []).append(j)
    order, pose, stack = [], {root: np.eye(4)}, [root]
    while stack:
        link = stack.pop(0)
        order.append(link)
        for j in below.get(link, []):
            pose[j.child] = pose[link] @ (np.eye(4) if j.origin is None else j.origin)
            stack.append(j.child)
    return order, pose


def _joints(joint: yourdfpy.Joint, name: str, parent: str | None, warnings: list[str]) -> list[FileJoint]:
    axis = np.array([1.0, 0.0, 0.0]) if joint.axis is None else np.asarray(joint.axis, dtype=float)
    damping = float(joint.dynamics.damping or 0.0) if joint.dynamics is not None else 0.0
    if joint.dynamics is not None and joint.dynamics.friction and float(joint.dynamics.friction):
        warnings.append(f"joint '{joint.name}': dry friction is not carried over")
    if joint.mimic is not None:
        warnings.append(f"joint '{joint.name}' mimics '{joint.mimic.joint}'; it is imported as a joint of its own")
    limit = joint.limit
    lower = float(limit.lower) if joint.type in ("revolute", "prismatic") and limit and limit.lower is not None \
        else None
    upper = float(limit.upper) if joint.type in ("revolute", "prismatic") and limit and limit.upper is not None \
        else None
    if joint.type in ("revolute", "continuous"):
        return [FileJoint(name, "hinge", axis, lower=lower, upper=upper, damping=damping)]
    if joint.type == "prismatic":
        return [FileJoint(name, "slide", axis, lower=lower, upper=upper, damping=damping)]
    if joint.type == "floating":
        if parent is not None:
            raise UrdfError(f"joint '{joint.name}' is floating but its parent link is not the world (a massless "
                            "root link); physanim's free joint attaches a body to the world")
        return [FileJoint(name, "free", damping=damping)]
    if joint.type == "planar":  # the plane normal to the axis: two slides across it and a hinge about it
        n = axis / np.linalg.norm(axis)
        a = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        a /= np.linalg.norm(a)
        return [FileJoint(f"{name}_x", "slide", a, damping=damping),
                FileJoint(f"{name}_y", "slide", np.cross(n, a), damping=damping),
                FileJoint(f"{name}_theta", "hinge", n, damping=damping)]
    return []


def _rgba(material: yourdfpy.Material | None, named: dict[str, np.ndarray]) -> str:
    rgba = None
    if material is not None:
        rgba = material.color.rgba if material.color is not None else named.get(material.name)
    if rgba is None:
        return "#8aa4c8"
    return "#" + "".join(f"{int(round(255 * min(max(float(c), 0.0), 1.0))):02x}" for c in rgba[:3])


def _shape(geometry: yourdfpy.Geometry | None, origin: np.ndarray | None, color: str | None, path: Path | None,
           what: str | None, warnings: list[str]) -> FileShape | None:
    o = np.eye(4) if origin is None else origin
    pos, quat, color = o[:3, 3].copy(), quaternion(o[:3, :3]), color or "#8aa4c8"
    if geometry is None:
        return None
    if geometry.box is not None:
        return FileShape("box", [float(s) for s in geometry.box.size], pos, quat, color)
    if geometry.sphere is not None:
        return FileShape("sphere", [float(geometry.sphere.radius)], pos, quat, color)
    if geometry.cylinder is not None:
        return FileShape("cylinder", [float(geometry.cylinder.radius), float(geometry.cylinder.length)], pos,
                         qmul(quat, Y_FROM_Z), color)
    if geometry.mesh is not None:
        bounds = _mesh_bounds(geometry.mesh, path)
        if bounds is None:
            if what:
                warnings.append(f"{what}: mesh '{geometry.mesh.filename}' is not shown (its file is not at hand)")
            return None
        low, high = bounds
        if what:
            warnings.append(f"{what}: mesh '{geometry.mesh.filename}' is shown as the box of its bounds")
        return FileShape("box", [float(x) for x in high - low], pos + o[:3, :3] @ ((low + high) / 2), quat, color)
    return None


def _mesh_bounds(mesh: yourdfpy.Mesh, path: Path | None) -> tuple[np.ndarray, np.ndarray] | None:
    """The mesh's bounding box in the link frame (scaled), when the file can be found beside the URDF."""
    if path is None:
        return None
    try:
        import trimesh

        loaded = trimesh.load(yourdfpy.filename_handler_magic(mesh.filename, dir=str(path.parent)), force="mesh")
        scale = np.ones(3) if mesh.scale is None else np.broadcast_to(np.asarray(mesh.scale, dtype=float), (3,))
        return loaded.bounds[0] * scale, loaded.bounds[1] * scale
    except Exception:  # any unreadable mesh: shown as nothing, said so
        return None


def _notes(robot: yourdfpy.Robot, warnings: list[str]) -> None:
    if robot.transmission:
        warnings.append(f"{len(robot.transmission)} transmission(s) not carried over (each moving joint has a motor)")
    if robot.gazebo:
        warnings.append(f"{len(robot.gazebo)} gazebo element(s) not carried over")

"""MJCF (MuJoCo's XML) in: MuJoCo's own compiler reads the file, physanim takes the compiled model.

The compiled MjModel has everything resolved: defaults and classes, frames (euler, axisangle,
xyaxes, fromto...), inertias (diagonal, full, or inferred from the geoms). This module reads it
into the importers' tree (tree.py), which inverts physanim's export (models/mjcf.py): hinge ->
revolute, slide -> prismatic, ball -> ball, free -> free, no joint -> fixed, the export's
`<j>_x, <j>_y, <j>_theta` -> planar; contact spheres (radius at most 5 mm, colliding) -> contact
points; motors on joints -> actuators.
"""

from __future__ import annotations

import warnings as warnings_module
from pathlib import Path

import mujoco
import numpy as np

from physanim.models.importers.frames import Y_FROM_Z, Y, qmul, rotation, up_rotation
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

_JOINT_TYPES = {mujoco.mjtJoint.mjJNT_FREE: "free", mujoco.mjtJoint.mjJNT_BALL: "ball",
                mujoco.mjtJoint.mjJNT_SLIDE: "slide", mujoco.mjtJoint.mjJNT_HINGE: "hinge"}
_G = mujoco.mjtGeom
MARKER_RADIUS = 0.005  # physanim's export writes contact points as spheres of this radius


class MjcfError(ValueError):
    """MuJoCo refused the file: its message names the element and line."""


def compile_mjcf(text: str, path: Path | None = None, notes: list[str] | None = None) -> mujoco.MjModel:
    """MuJoCo's compiled model of the text (a file path lets it find included files and meshes); MuJoCo's own
    warnings (deprecated attributes) go to `notes`."""
    try:
        with warnings_module.catch_warnings(record=True) as caught:
            warnings_module.simplefilter("always")
            spec = mujoco.MjSpec.from_file(str(path)) if path is not None else mujoco.MjSpec.from_string(text)
            compiled = spec.compile()
        if notes is not None:
            notes += [f"MuJoCo: {w.message}" for w in caught]
        return compiled
    except Exception as error:  # mujoco raises ValueError (parse) or its own error type (compile)
        raise MjcfError("MuJoCo: " + "; ".join(line.strip() for line in str(error).splitlines() if line.strip())) \
            from None


def read_mjcf(text: str, *, name: str | None = None, contacts: dict[str, list[list[float]]] | None = None,
              path: Path | None = None) -> tuple[Translated, list[str], np.ndarray]:
    """The physanim model of an MJCF document, the warnings, and the turn `up` applied to its frames."""
    warnings: list[str] = []
    m = compile_mjcf(text, path, warnings)
    up = up_rotation(_down(m))
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)  # body orientations at the file's zero, for the lowest points
    file_up = up.T @ Y
    body_names, joint_names = _names(m, warnings)
    children = {int(m.body_parentid[b]) for b in range(1, m.nbody)}
    bodies = []
    for b in range(1, m.nbody):
        parent = int(m.body_parentid[b])
        fb = FileBody(
            name=body_names[b], parent=body_names[parent] if parent else None,
            position=m.body_pos[b].copy(), quat=m.body_quat[b].copy(), mass=float(m.body_mass[b]),
            com=m.body_ipos[b].copy(),
        )
        Q = rotation(m.body_iquat[b])
        fb.inertia = Q @ np.diag(m.body_inertia[b]) @ Q.T
        for j in range(int(m.body_jntadr[b]), int(m.body_jntadr[b] + m.body_jntnum[b])):
            fb.joints.append(_joint(m, j, joint_names[j], warnings))
        down = d.xmat[b].reshape(3, 3).T @ -file_up  # the world's down in the body frame
        _shapes(m, b, fb, down, leaf=b not in children, warnings=warnings)
        bodies.append(fb)
    _notes(m, joint_names, warnings)
    model_name = safe_name(name or m.names[:m.names.index(b"\0")].decode() or "imported", "imported", set(), [])
    actuators = _actuators(m, joint_names, warnings)
    translated = translate(model_name, f"imported from MJCF ({m.nbody - 1} bodies)", bodies, actuators,
                           m.opt.gravity.copy(), up, warnings, contacts)
    return translated, warnings, up


def _down(m: mujoco.MjModel) -> np.ndarray:
    """Which way is down: gravity's direction; without gravity, into the world's floor plane if it has one."""
    if np.linalg.norm(m.opt.gravity) > 0:
        return m.opt.gravity.copy()
    planes = [g for g in np.flatnonzero(m.geom_bodyid == 0) if m.geom_type[g] == _G.mjGEOM_PLANE]
    return -rotation(m.geom_quat[planes[0]])[:, 2] if planes else np.zeros(3)


def _names(m: mujoco.MjModel, warnings: list[str]) -> tuple[dict[int, str], dict[int, str]]:
    taken: set[str] = set()
    bodies = {b: safe_name(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b), f"body{b}", taken, warnings)
              for b in range(1, m.nbody)}
    # a welded body's joint takes the body's name, so joints must not take those
    joints_taken = {bodies[b] for b in range(1, m.nbody) if m.body_jntnum[b] == 0}
    joints = {}
    for j in range(m.njnt):
        body = bodies[int(m.jnt_bodyid[j])]
        joints[j] = safe_name(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j), f"{body}_joint{j}",
                              joints_taken, warnings)
    return bodies, joints


def _joint(m: mujoco.MjModel, j: int, name: str, warnings: list[str]) -> FileJoint:
    kind = _JOINT_TYPES[int(m.jnt_type[j])]
    qadr, vadr = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
    nv = {"free": 6, "ball": 3}.get(kind, 1)
    damping = m.dof_damping[vadr:vadr + nv]
    if np.ptp(damping) > 0:
        warnings.append(f"joint '{name}': damping differs between its DOFs; the largest, {damping.max()}, is kept")
    one = kind in ("hinge", "slide")
    limited = bool(m.jnt_limited[j])
    return FileJoint(
        name=name, type=kind, axis=m.jnt_axis[j].copy(), anchor=m.jnt_pos[j].copy(),
        zero=float(m.qpos0[qadr]) if one else 0.0,
        lower=float(m.jnt_range[j, 0]) if limited else None, upper=float(m.jnt_range[j, 1]) if limited else None,
        damping=float(damping.max()), stiffness=float(m.jnt_stiffness[j]),
        springref=float(m.qpos_spring[qadr]) if one else 0.0,
    )


def _color(rgba: np.ndarray) -> str:
    return "#" + "".join(f"{int(round(255 * min(max(c, 0.0), 1.0))):02x}" for c in rgba[:3])


def _shapes(m: mujoco.MjModel, b: int, fb: FileBody, down: np.ndarray, *, leaf: bool, warnings: list[str]) -> None:
    """The body's geoms as display shapes, marker spheres as contact points, and a leaf's lowest points."""
    for g in np.flatnonzero(m.geom_bodyid == b):
        kind, size = int(m.geom_type[g]), m.geom_size[g]
        pos, quat = m.geom_pos[g].copy(), m.geom_quat[g].copy()
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or f"{fb.name}_geom{g}"
        collides = bool(m.geom_contype[g] or m.geom_conaffinity[g])
        color = _color(m.geom_rgba[g])
        if kind == _G.mjGEOM_SPHERE and collides and size[0] <= MARKER_RADIUS + 1e-12:
            fb.markers.append((name, pos))
            continue
        if kind == _G.mjGEOM_SPHERE:
            shape = FileShape("sphere", [float(size[0])], pos, quat, color)
        elif kind in (_G.mjGEOM_CAPSULE, _G.mjGEOM_CYLINDER):
            shape = FileShape("capsule" if kind == _G.mjGEOM_CAPSULE else "cylinder",
                              [float(size[0]), 2 * float(size[1])], pos, qmul(quat, Y_FROM_Z), color)
        elif kind == _G.mjGEOM_BOX:
            shape = FileShape("box", [2 * float(s) for s in size], pos, quat, color)
        elif kind in (_G.mjGEOM_ELLIPSOID, _G.mjGEOM_MESH):
            centre, half = m.geom_aabb[g, :3], m.geom_aabb[g, 3:]
            shape = FileShape("box", [2 * float(h) for h in half], pos + rotation(quat) @ centre, quat, color)
            warnings.append(f"geom '{name}' ({'mesh' if kind == _G.mjGEOM_MESH else 'ellipsoid'}) is shown as the "
                            "box of its bounds")
        else:
            warnings.append(f"geom '{name}' (type {_G(kind).name.removeprefix('mjGEOM_').lower()}) is not shown")
            continue
        fb.shapes.append(shape)
        if collides and leaf:
            fb.feet += lowest_points(shape, down)


def _actuators(m: mujoco.MjModel, joint_names: dict[int, str], warnings: list[str]) -> list[FileActuator]:
    out: list[FileActuator] = []
    taken: set[str] = set()
    for k in range(m.nu):
        name = safe_name(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, k), f"actuator{k}", taken, warnings)
        plain = (m.actuator_trntype[k] == mujoco.mjtTrn.mjTRN_JOINT and m.actuator_dyntype[k] == 0
                 and m.actuator_gaintype[k] == 0 and m.actuator_biastype[k] == 0)
        if not plain:
            warnings.append(f"actuator '{name}' is not a motor on a joint (a servo, a muscle, a tendon's or a site's): "
                            "left out")
            continue
        gears = m.actuator_gear[k] * m.actuator_gainprm[k, 0]
        nonzero = np.flatnonzero(gears)
        if len(nonzero) != 1:
            warnings.append(f"actuator '{name}' drives several DOFs of one joint at once: left out")
            continue
        lower, upper = m.actuator_ctrlrange[k] if m.actuator_ctrllimited[k] else (-1e3, 1e3)
        if lower > 0 or upper < 0:
            warnings.append(f"actuator '{name}': its control range [{lower}, {upper}] is widened to include 0")
        if m.actuator_forcelimited[k]:
            warnings.append(f"actuator '{name}': its force range is not carried over (only the control range)")
        out.append(FileActuator(name, joint_names[int(m.actuator_trnid[k, 0])], int(nonzero[0]),
                                float(gears[nonzero[0]]), float(min(lower, 0.0)), float(max(upper, 0.0))))
    return out


def _notes(m: mujoco.MjModel, joint_names: dict[int, str], warnings: list[str]) -> None:
    """What the model has that physanim's does not."""
    for what, per_dof in (("armature (rotor inertia)", m.dof_armature), ("dry friction (frictionloss)",
                                                                          m.dof_frictionloss)):
        joints = sorted({joint_names[int(m.dof_jntid[k])] for k in np.flatnonzero(per_dof)})
        if joints:
            warnings.append(f"{what} of {len(joints)} joint(s) is not carried over: {', '.join(joints)}")
    dropped = {"tendons": m.ntendon, "equality constraints": m.neq, "sites": m.nsite, "cameras": m.ncam,
               "lights": m.nlight, "sensors": m.nsensor, "contact pairs and exclusions": m.npair + m.nexclude,
               "keyframes": m.nkey, "mocap bodies": m.nmocap}
    for what, count in dropped.items():
        if count:
            warnings.append(f"{count} {what} not carried over")
    world = [g for g in np.flatnonzero(m.geom_bodyid == 0)]
    if world:
        warnings.append(f"{len(world)} geom(s) of the world (a floor, walls) not carried over: physanim's ground is "
                        "the plane y = 0")
    if m.opt.density or m.opt.viscosity or m.opt.wind.any():
        warnings.append("the medium (density, viscosity, wind) is not carried over")
    if m.body_gravcomp.any():
        warnings.append("gravity compensation (gravcomp) is not carried over")

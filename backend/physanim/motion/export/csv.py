"""CSV: one row per sample; the time, every coordinate, then every force series, units in the header.

`t [s], hip_l [rad], base_x [m], hip_l_motor [N m], contact:toe:normal [N], ...`. Units come from the
model's joint types (a coordinate or force of a revolute joint is rad / N m, of a prismatic joint
m / N, a planar joint's x and y m / N and its theta rad / N m, quaternion components are `[-]`,
dimensionless); a force series named by an actuator takes the unit of the DOF it drives. A name whose
unit the model does not tell (no model given, or a series the model does not name) is written
`[?]`: unknown, not guessed. Numbers are written in full precision (Python's shortest round-trip form).
"""

from __future__ import annotations

import csv
import io

import numpy as np

from physanim.models.schema import Q_SUFFIXES, V_SUFFIXES, Model
from physanim.motion.document import Motion
from physanim.motion.export import Format

UNKNOWN = "?"
DIMENSIONLESS = "-"

# unit of each DOF by joint type, indexed like the joint's coordinate (or velocity) suffixes
_COORDINATE_UNITS = {"revolute": ("rad",), "prismatic": ("m",), "planar": ("m", "m", "rad"),
                     "ball": (DIMENSIONLESS,) * 4, "free": ("m",) * 3 + (DIMENSIONLESS,) * 4}
_FORCE_UNITS = {"revolute": ("N m",), "prismatic": ("N",), "planar": ("N", "N", "N m"),
                "ball": ("N m",) * 3, "free": ("N",) * 3 + ("N m",) * 3}


def coordinate_units(model: Model) -> dict[str, str]:
    """Coordinate name -> its unit."""
    return _units(model, Q_SUFFIXES, _COORDINATE_UNITS)


def force_units(model: Model) -> dict[str, str]:
    """Force series name -> its unit: generalized forces by velocity name, actuators by the DOF they drive,
    contact forces N, muscle activations dimensionless."""
    by_dof = _units(model, V_SUFFIXES, _FORCE_UNITS)
    joints = {b.joint_name: b.joint for b in model.bodies}
    for actuator in model.actuators:
        joint = joints[actuator.joint]
        by_dof[actuator.name] = _FORCE_UNITS[joint.type][actuator.dof]
    return by_dof


def _units(model: Model, suffixes: dict[str, tuple[str, ...]], units: dict[str, tuple[str, ...]]) -> dict[str, str]:
    out: dict[str, str] = {}
    for body in model.bodies:
        joint = body.joint
        if joint.type in suffixes:
            out |= {f"{body.joint_name}_{s}": u for s, u in zip(suffixes[joint.type], units[joint.type], strict=True)}
        elif joint.type in units:
            out[body.joint_name] = units[joint.type][0]
    return out


def force_unit(name: str, known: dict[str, str]) -> str:
    if name in known:
        return known[name]
    if name.startswith("contact:"):
        return "N"
    if name.startswith("muscle:"):
        return DIMENSIONLESS  # an activation, 0 to 1
    return UNKNOWN


def header(motion: Motion, model: Model | None) -> list[str]:
    """The column titles: `name [unit]`. A force named like a coordinate (inverse dynamics names generalized
    forces by their DOF) differs from it by its unit; where the units are equal too it is `force:<name>`."""
    q_units = coordinate_units(model) if model else {}
    f_units = force_units(model) if model else {}
    titles = ["t [s]"] + [f"{name} [{q_units.get(name, UNKNOWN)}]" for name in motion.coordinates]
    for name in motion.forces:
        title = f"{name} [{force_unit(name, f_units)}]"
        titles.append(f"force:{title}" if title in titles else title)
    return titles


def write(motion: Motion, model: Model | None) -> bytes:
    """The Motion as CSV text (UTF-8), one row per sample."""
    columns = [motion.times, *motion.coordinates.values(), *motion.forces.values()]
    rows = np.column_stack([np.asarray(c, dtype=float) for c in columns]) if motion.times else np.zeros((0, 1))
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header(motion, model))
    writer.writerows(rows.tolist())  # floats as repr: the shortest text that reads back to the same double
    return out.getvalue().encode()


FORMAT = Format(name="csv", suffix=".csv", media_type="text/csv; charset=utf-8", write=write)

"""Models of the simple objects a scene is made of: a particle (a point mass moving in x, y, z).

A particle is three massless slides in a row (x, y, z) carrying a point mass, each slide with a
thruster (an actuator of gear 1): its coordinates are its position, its generalized forces the
force on it, and it takes part in a merged scene like any articulated figure.
"""

from __future__ import annotations

from physanim.models.geometry import Geometry
from physanim.models.schema import Actuator, Body, Joint, Model

AXES = (("x", (1.0, 0.0, 0.0)), ("y", (0.0, 1.0, 0.0)), ("z", (0.0, 0.0, 1.0)))


def particle_model(*, mass: float, radius: float = 0.05, max_force: float = 1e6, gravity: float = 0.0,
                   color: str = "#f0a040") -> Model:
    """A point mass of `mass` kg; joints x, y, z (m); thrusters fx, fy, fz limited to +-max_force (N)."""
    bodies = []
    for k, (axis, direction) in enumerate(AXES):
        last = k == len(AXES) - 1
        bodies.append(Body(
            name="mass" if last else f"slide_{axis}", parent=None if k == 0 else bodies[-1].name,
            joint=Joint(name=axis, type="prismatic", axis=direction), massless=not last, mass=mass if last else 0.0,
            geometry=[Geometry(type="sphere", size=[radius], color=color)] if last else []))
    actuators = [Actuator(name=f"f{axis}", joint=axis, lower=-max_force, upper=max_force) for axis, _ in AXES]
    return Model(name="particle", gravity=(0.0, gravity, 0.0), bodies=bodies, actuators=actuators)

"""Articulated-body dynamics on CasADi types: one code path for numbers and for symbols.

Layers, bottom up: spatial (6D algebra on scalars) and inertia, articulation (a Model as
Featherstone's tree of links), joints, kinematics, rnea / crba / aba (the recursive algorithms),
linalg (L^T D L solves), forces (passive, actuators, ground contact), energy, integrators,
functions (named casadi.Functions built once per model), compile (C code cached by hash), and
on top api and simulate, what tasks call.
"""

from physanim.dynamics.api import (
    body_poses,
    contact_points_world,
    forward_dynamics,
    hybrid_dynamics,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix,
    neutral_configuration,
    point_force,
    potential_energy,
)
from physanim.dynamics.articulation import Articulation, articulation
from physanim.dynamics.compile import compile_function
from physanim.dynamics.simulate import Rollout, Trajectory, rollout, simulate, step_function

__all__ = [
    "Articulation",
    "Rollout",
    "Trajectory",
    "articulation",
    "body_poses",
    "compile_function",
    "contact_points_world",
    "forward_dynamics",
    "hybrid_dynamics",
    "inverse_dynamics",
    "kinetic_energy",
    "mass_matrix",
    "neutral_configuration",
    "point_force",
    "potential_energy",
    "rollout",
    "simulate",
    "step_function",
]

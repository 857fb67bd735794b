"""A Figure: one model compiled once, what every algorithm, plant and transcription works on.

`Figure.of(model)` hashes the model's content once and returns the figure of that content, built
the first time in this process: Featherstone's articulation of the model (articulation.py), the
index maps the tasks need (coordinate and velocity names, the floating base's DOFs, where
quaternions sit, each actuator's generalized force), and the model's named CasADi functions
(inverse and forward dynamics, kinematics, contact points, centre of mass, ...), each built on
first use and kept in the process cache under the figure's key. The algorithms stay free
functions over the articulation (rnea.py, aba.py, ...): a Figure is data and a memo of what was
derived from it, never a place for physics.

Pass the figure down instead of the model: `Figure.of` costs a JSON dump and a hash, so a task
calls it once per solve.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np
from pydantic import BaseModel

from physanim import cache
from physanim.dynamics import functions as fn
from physanim.dynamics.articulation import Articulation, Drive, build_articulation
from physanim.models.fields import normalize_quaternions
from physanim.models.schema import GroundContact, Model

FIGURES = 64  # figures kept per process; a server meets many inline models over its life
FUNCTIONS = 512  # named functions kept per process, over all figures


def model_key(model: Model) -> str:
    """The hash of a model's content: equal models share one figure and its compiled functions."""
    return hashlib.sha256(model.model_dump_json().encode()).hexdigest()[:20]


@dataclass(frozen=True, eq=False)
class Figure:
    model: Model  # a private copy: the figure describes the model as it was when compiled
    key: str
    articulation: Articulation

    @classmethod
    def of(cls, model: Model | Figure) -> Figure:
        """The figure of this model's content (a figure is returned as it is)."""
        if isinstance(model, Figure):
            return model
        key = model_key(model)
        return cache.memo("figures", key, lambda: cls(model.model_copy(deep=True), key, build_articulation(model)),
                          size=FIGURES)

    # --- sizes and names ---------------------------------------------------------------------

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def planar(self) -> bool:
        return self.model.planar

    @property
    def nq(self) -> int:
        return self.articulation.nq

    @property
    def nv(self) -> int:
        return self.articulation.nv

    @property
    def nu(self) -> int:
        return self.articulation.nu

    @cached_property
    def coordinates(self) -> tuple[str, ...]:
        return tuple(self.model.coordinate_names())

    @cached_property
    def velocities(self) -> tuple[str, ...]:
        return tuple(self.model.velocity_names())

    @cached_property
    def actuators(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.model.actuators)

    @cached_property
    def bodies(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.model.bodies)

    @cached_property
    def contacts(self) -> tuple[str, ...]:
        """Contact points that can move (a point welded to the world is left out), in the model's order."""
        return tuple(c.name for c in self.articulation.contacts)

    @cached_property
    def contact_body(self) -> dict[str, str]:
        return {c.name: c.body for c in self.articulation.contacts}

    @property
    def drives(self) -> tuple[Drive, ...]:
        return self.articulation.drives

    @cached_property
    def total_mass(self) -> float:
        return float(sum(b.mass for b in self.model.bodies))

    # --- index maps --------------------------------------------------------------------------

    @cached_property
    def quaternion_slices(self) -> tuple[int, ...]:
        """q indices where a quaternion [w, x, y, z] starts (ball and free joints)."""
        return tuple(self.model.quaternion_starts())

    @cached_property
    def scalar_dofs(self) -> dict[int, int]:
        """v index -> q index of every DOF whose coordinate is one number with q' = v (hinges, slides, planar
        x y theta): the DOFs a motion can be given to."""
        return {k: self.coordinates.index(n) for k, n in enumerate(self.velocities) if n in self.coordinates}

    @cached_property
    def base_parts(self) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """The floating base's translational and rotational velocity indices (planar: x, y | theta; free: v | w):
        the DOFs of root planar and free joints, which no actuator drives."""
        linear: list[int] = []
        angular: list[int] = []
        v = 0
        for b in self.model.bodies:
            if b.parent is None and b.joint.type in ("planar", "free"):
                split = 2 if b.joint.type == "planar" else 3
                linear += range(v, v + split)
                angular += range(v + split, v + b.joint.nv)
            v += b.joint.nv
        return tuple(linear), tuple(angular)

    @cached_property
    def floating_base_dofs(self) -> tuple[int, ...]:
        linear, angular = self.base_parts
        return tuple(sorted(linear + angular))

    @cached_property
    def actuation(self) -> np.ndarray:
        """B (nv x nu): the generalized force of each actuator per unit of control (its gear at its DOF)."""
        B = np.zeros((self.nv, self.nu))
        for k, drive in enumerate(self.drives):
            B[drive.v_index, k] = drive.gear
        return B

    def actuator_forces(self, controls: np.ndarray) -> np.ndarray:
        """Each actuator's force gear * clip(u, lower, upper) (N m or N, before mapping to DOFs), rows of controls."""
        lower = np.array([d.lower for d in self.drives])
        upper = np.array([d.upper for d in self.drives])
        gear = np.array([d.gear for d in self.drives])
        return gear * np.clip(controls, lower, upper)

    def generalized_forces(self, controls: np.ndarray) -> np.ndarray:
        """Rows of actuator controls -> the generalized forces (n, nv) the actuators apply (clipped, geared)."""
        forces = self.actuator_forces(controls)
        out = np.zeros((*np.shape(controls)[:-1], self.nv))
        for j, drive in enumerate(self.drives):
            out[..., drive.v_index] += forces[..., j]
        return out

    def neutral_configuration(self) -> np.ndarray:
        """q with every coordinate zero and every quaternion the identity."""
        return self.model.neutral_configuration()

    def normalized(self, q: np.ndarray) -> np.ndarray:
        """q (one state or a batch) with each quaternion scaled to unit length (a ValueError for a zero one)."""
        return normalize_quaternions(self.model, q)

    # --- named functions, built once per figure ------------------------------------------------

    def _function(self, build: Any, *args: Any) -> ca.Function:
        key = (self.key, build.__name__, *(a.model_dump_json() if isinstance(a, BaseModel) else a for a in args))
        return cache.memo("dynamics.functions", key, lambda: build(self, *args), size=FUNCTIONS)

    def inverse_dynamics_function(self, passive: bool = True) -> ca.Function:
        """(q, v, a, f_ext) -> tau, by the recursive Newton-Euler algorithm."""
        return self._function(fn.inverse_dynamics_function, passive)

    def body_inverse_dynamics_function(self, body: str) -> ca.Function:
        """(q, v, a) -> the generalized forces `body`'s own inertia takes (its share of inverse dynamics)."""
        return self._function(fn.body_inverse_dynamics_function, body)

    def forward_dynamics_function(self, passive: bool = True) -> ca.Function:
        """(q, v, tau, f_ext) -> a, by the articulated-body algorithm."""
        return self._function(fn.forward_dynamics_function, passive)

    def forward_dynamics_crba_function(self, passive: bool = True) -> ca.Function:
        """(q, v, tau, f_ext) -> a = M^-1 (tau - h): a second route, to cross-check the ABA."""
        return self._function(fn.forward_dynamics_crba_function, passive)

    def mass_matrix_function(self) -> ca.Function:
        """q -> M(q), by the composite-rigid-body algorithm."""
        return self._function(fn.mass_matrix_function)

    def hybrid_dynamics_function(self, motion_mask: tuple[bool, ...], passive: bool = True) -> ca.Function:
        """(q, v, tau_given, a_given, f_ext) -> (a, tau), DOF k's motion given iff motion_mask[k]."""
        return self._function(fn.hybrid_dynamics_function, tuple(bool(m) for m in motion_mask), passive)

    def kinematics_function(self) -> ca.Function:
        """q -> (positions 3 x n_bodies, rotations 9 x n_bodies row-major) in the world."""
        return self._function(fn.kinematics_function)

    def contact_function(self) -> ca.Function:
        """(q, v) -> (positions, velocities) of the contact points, 3 x n_contacts each, world frame."""
        return self._function(fn.contact_function)

    def contact_jacobian_function(self) -> ca.Function:
        """q -> (positions 3 x n_contacts, velocity Jacobian d vec(velocities) / d v)."""
        return self._function(fn.contact_jacobian_function)

    def contact_acceleration_function(self) -> ca.Function:
        """(q, v, a) -> J a + J' v of each contact point, 3 x n_contacts (world)."""
        return self._function(fn.contact_acceleration_function)

    def ground_force_function(self, ground: GroundContact) -> ca.Function:
        """(q, v) -> the spring-damper ground's force on each contact point, 3 x n_contacts (world, N)."""
        return self._function(fn.ground_force_function, ground)

    def energy_function(self) -> ca.Function:
        """(q, v) -> (kinetic, potential) energy (J)."""
        return self._function(fn.energy_function)

    def com_function(self) -> ca.Function:
        """(q, v) -> (position, velocity) of the centre of mass (world)."""
        return self._function(fn.com_function)

    def point_function(self, body: str, offset: tuple[float, float, float]) -> ca.Function:
        """(q, v) -> (position, velocity) in the world of a point fixed in `body` (offset in its frame, m)."""
        return self._function(fn.point_function, body, tuple(float(x) for x in offset))

    def frame_function(self, body: str) -> ca.Function:
        """(q, v) -> (rotation 3 x 3, angular velocity) of `body` in the world."""
        return self._function(fn.frame_function, body)

    def configuration_rate_function(self) -> ca.Function:
        """(q, v) -> dq/dt."""
        return self._function(fn.configuration_rate_function)

    def normalize_function(self) -> ca.Function:
        """q -> q with unit quaternions."""
        return self._function(fn.normalize_function)

    def rates_to_velocities_function(self) -> ca.Function:
        """(q, q', q'') -> (v, v'): generalized velocities and accelerations of coordinate rates."""
        return self._function(fn.rates_to_velocities_function)

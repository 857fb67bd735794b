"""Contact forces of a floating-base figure from its inverse dynamics.

No actuator drives the floating base (a root planar or free joint), so the generalized force the
motion needs there, tau_b, must come from the ground through the contact points in stance:
tau_b = sum_c J_c,b^T f_c, with J_c the contact point's velocity Jacobian (world frame). Each f_c
is unilateral with Coulomb friction: f_c lies in the friction cone |f_t| <= mu f_n, f_n >= 0. The
cone is written as the nonnegative combinations of its edges e_j = n + mu t_j (exact for planar
figures, two edges; an inscribed pyramid of eight edges in 3D), f_c = sum_j lambda_cj e_j,
lambda >= 0, so the split is the nonnegative least-squares problem

    minimize |G lambda - tau_b|^2 + eps^2 |lambda|^2  subject to lambda >= 0,

whose small regularization picks the least force among equivalent splits (double stance). On the
active edges the eps -> 0 limit (the minimum-norm least-squares solution) is taken when it stays
nonnegative. What is left, tau_b - G lambda, is the part of the motion no contact can explain.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np
from scipy.optimize import nnls

from physanim import dynamics as D
from physanim.dynamics import functions as fn
from physanim.models import Model

REGULARIZATION = 1e-4  # eps, relative to Jacobian entries of order 1 (N per unit edge weight)


@dataclass
class Split:
    forces: np.ndarray  # (n_contacts, 3) world frame, zero for points off the ground
    residual: np.ndarray  # (n_base,) the base's generalized force no contact explains


def friction_edges(mu: float, planar: bool) -> np.ndarray:
    """(n_edges, 3) world-frame edge directions of the friction cone, normal +y."""
    if planar:
        return np.array([[mu, 1.0, 0.0], [-mu, 1.0, 0.0]])
    phi = np.arange(8) * np.pi / 4
    return np.stack([mu * np.cos(phi), np.ones(8), mu * np.sin(phi)], axis=1)


@lru_cache(maxsize=32)
def _contact_jacobian(model_json: str) -> ca.Function:
    model = Model.model_validate_json(model_json)
    art = D.articulation(model)
    q, v = ca.SX.sym("q", model.nq), ca.SX.sym("v", model.nv)
    position, velocity = fn.contact_function(art)(q, v)
    return ca.Function("contact_jacobian", [q], [position, ca.jacobian(ca.vec(velocity), v)], ["q"], ["p", "J"])


def contact_kinematics(model: Model, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: contact point positions (N, n_c, 3) and velocity Jacobians (N, n_c, 3, nv), world frame."""
    n, nc = len(q), len(D.articulation(model).contacts)
    p, J = _contact_jacobian(model.model_dump_json()).map(n)(q.T)
    positions = np.array(p).T.reshape(n, nc, 3)
    jacobians = np.array(J).reshape(nc, 3, n, model.nv).transpose(2, 0, 1, 3)
    return positions, jacobians


def split_base_force(tau_base: np.ndarray, jacobians: np.ndarray, base: list[int], stance: np.ndarray,
                     edges: np.ndarray) -> Split:
    """One sample: tau_base (n_b,), jacobians (n_c, 3, nv), stance (n_c,) bool, edges (n_e, 3)."""
    nc, ne = jacobians.shape[0], edges.shape[0]
    forces = np.zeros((nc, 3))
    active = np.flatnonzero(stance)
    if not len(active):
        return Split(forces, tau_base.copy())
    # column (c, j): generalized base force of a unit force along edge j at contact c
    G = np.concatenate([jacobians[c][:, base].T @ edges.T for c in active], axis=1)
    A = np.vstack([G, REGULARIZATION * np.eye(G.shape[1])])
    b = np.concatenate([tau_base, np.zeros(G.shape[1])])
    weights, _ = nnls(A, b, maxiter=50 * A.shape[1])
    on = weights > 0
    if on.any():
        exact = np.zeros_like(weights)
        exact[on] = np.linalg.lstsq(G[:, on], tau_base, rcond=None)[0]
        if np.all(exact[on] >= 0) and np.linalg.norm(G @ exact - tau_base) <= np.linalg.norm(G @ weights - tau_base):
            weights = exact
    for i, c in enumerate(active):
        forces[c] = weights[i * ne:(i + 1) * ne] @ edges
    return Split(forces, tau_base - G @ weights)

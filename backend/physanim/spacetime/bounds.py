"""Per-solve bounds on the variables: phase durations, contact forces in their cones, joint and torque limits.

Bounds are values, not structure: a solver built once takes new ones at every solve.
"""

from __future__ import annotations

import numpy as np

from physanim.dynamics.figure import Figure
from physanim.spacetime.problem import Problem, torque_limits
from physanim.spacetime.transcription import Transcribed
from physanim.spacetime.transcription.base import edges_per_point


def variable_bounds(problem: Problem, tr: Transcribed) -> tuple[np.ndarray, np.ndarray]:
    n = tr.nlp.n_variables
    lbx, ubx = np.full(n, -np.inf), np.full(n, np.inf)
    free = [p.bounds() for p in problem.phases if p.free]
    if free:
        lbx[tr.duration_index], ubx[tr.duration_index] = np.array(free, dtype=float).T
    # the ground pushes, never pulls, within the friction cone; with a margin, each edge of a point's cone
    # carries a share of it, so f_n >= margin and |f_t| <= mu (f_n - margin)
    lbx[tr.edge_index] = problem.contact_margin / edges_per_point(Figure.of(problem.model)) \
        if problem.contact_margin else 0.0
    model = problem.model
    coordinates, actuators = model.coordinate_names(), [a.name for a in model.actuators]
    for c in problem.constraints:
        if c.type == "joint_limits":
            limits = c.limits if c.limits is not None else {
                b.joint_name: (-np.inf if b.joint.lower is None else b.joint.lower,
                               np.inf if b.joint.upper is None else b.joint.upper)
                for b in model.bodies if b.joint.type in ("revolute", "prismatic")
                and (b.joint.lower is not None or b.joint.upper is not None)}
            for name, (lo, hi) in limits.items():
                idx = tr.q_index[coordinates.index(name)]
                lbx[idx], ubx[idx] = np.maximum(lbx[idx], lo), np.minimum(ubx[idx], hi)
        elif c.type == "torque_limits" and not c.elastic:  # elastic ones are rows (assemble.py)
            for name, (lo, hi) in torque_limits(problem, c).items():
                idx = tr.u_index[actuators.index(name)]
                lbx[idx], ubx[idx] = np.maximum(lbx[idx], lo), np.minimum(ubx[idx], hi)
    for row in tr.elastic:
        lbx[row.index] = 0.0
    return lbx, ubx

"""Control points (Cohen 1992; Liu, Gortler & Cohen 1994): every coordinate is, phase by phase, a
clamped cubic B-spline whose control points are the NLP's variables (splines.py).

The equations hold at the phase's steps + 1 equally spaced collocation nodes, where q, v and a are
the spline and its derivatives (v = q'(s) / T, a = q''(s) / T^2 for a phase of duration T). The
torques there are what inverse dynamics needs (rows ID(q, v, a, f) = B u; u stays an auxiliary
variable per node because the objective's Hessian is then a diagonal, and the dynamics rows are
compiled per kind of node, not expanded in the objective); contact forces are variables per node,
as in the other schemes. Integrals of squares are exact on the linear interpolant of the nodes'
values (assemble.objective, piecewise_linear): Simpson's weights would let torques that alternate
from node to node look cheaper than they are.

A point of the curve depends on four control points, with weights fixed by where it lies: the
weights are parameters of the NLP (`spline_basis`), so every node of a kind is one compiled
template. Phases are separate splines joined by rows: q continuous, v continuous or jumping by an
impact, contact held as in Hermite-Simpson. Joint limits bound the control points, which bounds
the curve (it lies in their convex hull).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from physanim.dynamics.figure import Figure
from physanim.spacetime.nlp import NLP
from physanim.spacetime.problem import NodeRef, Problem
from physanim.spacetime.transcription import assemble
from physanim.spacetime.transcription.base import (
    Elastic,
    Node,
    Parameters,
    Rows,
    Transcribed,
    Variables,
    contact_forces,
    edges_per_point,
    reach_of_variables,
)
from physanim.spacetime.transcription.finite_differences import _trajectory
from physanim.spacetime.transcription.guess import Guess, durations_of, forces_guess
from physanim.spacetime.transcription.hermite_simpson import hold_contacts
from physanim.spacetime.transcription.splines import DEGREE, SplineLayout

WEIGHTS = 3 * (DEGREE + 1)  # per node: value, first and second derivative weights of its four control points


BALL_AND_FREE = ("transcription bspline: a spline of control points has no quaternions yet (this model has ball or "
                 "free joints); use hermite_simpson or finite_differences")


def transcribe(problem: Problem, key: str, layout: SplineLayout) -> Transcribed:
    figure = Figure.of(problem.model)
    if figure.quaternion_slices:
        raise ValueError(BALL_AND_FREE)
    phases = problem.phases
    if len(layout.phases) != len(phases):
        raise ValueError(f"the spline layout has {len(layout.phases)} phases, the problem {len(phases)}")
    per_phase = [p.steps + 1 for p in phases]
    N = sum(per_phase)
    var, params, rows = Variables(), Parameters.of(problem, spline_basis=WEIGHTS * N), Rows()
    C = var.add("q", figure.nq, sum(layout.sizes))  # control points, phase after phase
    U = var.add("u", figure.nu, N)
    mu, weights, rho, basis = params["friction"], params["weights"], params["elastic_weight"], params["spline_basis"]
    elastic = Elastic(var)
    T = params.durations(var, phases)
    inverse = assemble.inverse_dynamics(figure, problem, params)
    contacts = [[c for c in figure.contacts if c in p.contacts] for p in phases]
    pushing = [contacts[i] for i, n in enumerate(per_phase) for _ in range(n)]
    k_edges = edges_per_point(figure)
    F = var.add("contact_force", k_edges * sum(len(c) for c in pushing))
    impacts = [i for i in range(1, len(phases)) if phases[i].impact and set(contacts[i]) - set(contacts[i - 1])]
    L = var.add("impulse", k_edges * sum(len(contacts[i]) for i in impacts))

    nodes: list[Node] = []
    event_node: dict[NodeRef, int] = {}
    constants: list[np.ndarray] = []
    start, offset, column, impulse_at = ca.SX(0), 0, 0, 0
    anchors: dict[str, ca.SX] = {}  # where each standing point is held, across phases
    for i, p in enumerate(phases):
        h = params.step(T, i)
        knots, base = layout.phases[i], layout.offsets[i]
        quadrature = np.r_[0.5, np.ones(p.steps - 1), 0.5]  # trapezoid (unused by the objective)
        for j in range(per_phase[i]):
            c = column + j
            m, w = knots.local(j / p.steps)
            constants.append(w.ravel())
            w0, w1, w2 = (basis[WEIGHTS * c + 4 * d: WEIGHTS * c + 4 * d + 4] for d in range(3))
            points = C[:, base + m: base + m + DEGREE + 1]
            size = k_edges * len(pushing[c])
            forces = contact_forces(figure, pushing[c], F[offset: offset + size], mu) if size else {}
            offset += size
            nodes.append(Node(i, j, start + h * j, ca.mtimes(points, w0), ca.mtimes(points, w1) / T[i],
                              ca.mtimes(points, w2) / T[i] ** 2, U[:, c], forces, h * quadrature[j],
                              tuple(contacts[i]), same_time_as_previous=(j == 0 and i > 0)))
            event_node[NodeRef(i, j)] = c
        if i > 0:
            impulse = None
            if i in impacts:
                size = k_edges * len(contacts[i])
                impulse = contact_forces(figure, contacts[i], L[impulse_at: impulse_at + size], mu)
                impulse_at += size
            assemble.add_junction(rows, figure, nodes, column, impulse, inverse)
        hold_contacts(rows, figure, nodes, column, per_phase[i], contacts[i], contacts[i - 1] if i > 0 else [],
                      i in impacts, level=problem.contact_height == "zero", held_by="position",
                      give=problem.ground_give, anchors=anchors)
        start, column = start + T[i], column + per_phase[i]

    assemble.add_dynamics(rows, figure, nodes, inverse)
    assemble.add_declared(rows, figure, problem, params, nodes, event_node, elastic)
    params.done()
    f = assemble.objective(problem, figure, weights, nodes, T, elastic, rho, piecewise_linear=True)
    g, lbg, ubg, blocks, block_nodes = rows.build()
    x = var.vector()
    nlp = NLP(x=x, p=params.p, f=f, g=g, lbg=lbg, ubg=ubg, blocks=blocks, variables=dict(var.slices))
    node_times = ca.Function("node_times", [x, params.p], [ca.vertcat(*[n.t for n in nodes])])
    durations = ca.Function("durations", [x, params.p], [T])
    force_nodes = np.repeat(np.arange(N), [k_edges * len(c) for c in pushing]).astype(int)
    impulse_nodes = np.repeat([sum(per_phase[:i]) for i in impacts], [k_edges * len(contacts[i]) for i in impacts])

    def reach(xv: np.ndarray, pv: np.ndarray) -> np.ndarray:
        """A control point moves the curve on its support; a node's torques and forces act at its instant."""
        t = np.asarray(node_times(xv, pv)).ravel()
        d = np.asarray(durations(xv, pv)).ravel()
        starts = np.concatenate([[0.0], np.cumsum(d)])
        out = reach_of_variables(var.size, np.stack([t, t], axis=-1),
                                 [(var.index("u"), np.arange(N)[None, :]),
                                  (np.arange(var.slices["contact_force"].start, var.slices["contact_force"].stop),
                                   force_nodes),
                                  (np.arange(var.slices["impulse"].start, var.slices["impulse"].stop), impulse_nodes)],
                                 elastic.rows)
        q_index = var.index("q")
        for i, knots in enumerate(layout.phases):
            for j in range(knots.size):
                lo, hi = knots.support(j)
                out[q_index[:, layout.offsets[i] + j]] = [starts[i] + d[i] * lo, starts[i] + d[i] * hi]
        return out

    return Transcribed(
        key=key, method="bspline", nlp=nlp, parameters=params, nodes=nodes, samples=list(range(N)),
        trajectory=_trajectory(x, params.p, figure, nodes), node_times=node_times, durations=durations,
        block_nodes=block_nodes, q_index=var.index("q"), u_index=var.index("u"),
        edge_index=np.concatenate([np.arange(var.slices[b].start, var.slices[b].stop)
                                   for b in ("contact_force", "impulse")]),
        duration_index=var.index("duration").ravel(),
        groups=rows.groups, elastic=elastic.rows,
        pack=lambda guess: pack(var, figure, problem, layout, pushing, guess),
        constants={"spline_basis": np.concatenate(constants).tolist()}, layout=layout, reach=reach,
    )


def pack(var: Variables, figure: Figure, problem: Problem, layout: SplineLayout, pushing: list[list[str]],
         guess: Guess) -> np.ndarray:
    """x0 of a guess: each phase's control points fitted to the guess's curve, torques at the nodes."""
    d = durations_of(problem, guess)
    starts = np.concatenate([[0.0], np.cumsum(d)])
    qf, uf = guess.curves()
    x0 = np.zeros(var.size)
    x0[var.slices["duration"]] = d[[p.free for p in problem.phases]]
    q_index = var.index("q")
    for i, knots in enumerate(layout.phases):
        s = np.linspace(0.0, 1.0, 8 * knots.size + 1)
        points = knots.fit(s, qf(starts[i] + d[i] * s))  # (K, nq)
        x0[q_index[:, layout.offsets[i]: layout.offsets[i] + knots.size]] = points.T
    if uf is not None:
        t = np.concatenate([starts[i] + d[i] * np.arange(p.steps + 1) / p.steps for i, p in enumerate(problem.phases)])
        x0[var.index("u")] = uf(t).T
    x0[var.slices["contact_force"]] = np.concatenate([forces_guess(figure, c) for c in pushing] or [np.zeros(0)])
    return x0

"""Hermite-Simpson collocation (separated form): q, v, a, u and contact forces are variables at
every knot and at every interval's midpoint; per interval of step h,

  q_m = (q_0 + q_1) / 2 + h (v_0 - v_1) / 8,      v_m = (v_0 + v_1) / 2 + h (a_0 - a_1) / 8,
  q_1 = q_0 + h (v_0 + 4 v_m + v_1) / 6,          v_1 = v_0 + h (a_0 + 4 a_m + a_1) / 6,

that is, q is the cubic Hermite interpolant of (q, v) and Simpson's rule integrates v and a.
The equations of motion hold at knots and midpoints (the implicit form, through inverse
dynamics). Each phase is its own segment: its first knot repeats the previous phase's last
instant, with q and v continuous and a, u and the contact forces free to jump (take-off and
touchdown change the forces at once).

Contact, without redundant rows: an arriving point starts at height 0, at rest after touchdown
(normal and one tangential component per rigid group), and its acceleration J a + J' v is zero at
every node of the stance; a point already in contact carries its state over by continuity.
Touchdown is a perfectly inelastic impact: v jumps by M^-1 J' (impulse), the impulse within the
friction cone (`impact` rows); with `impact: false` v is continuous and the point lands at rest.
"""

from __future__ import annotations

from typing import Literal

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
    force_layout,
    nodes_of_variables,
    reach_of_variables,
    tangential_axes,
    tangential_groups,
)
from physanim.spacetime.transcription.finite_differences import _trajectory
from physanim.spacetime.transcription.guess import pack_hermite_simpson
from physanim.spacetime.transcription.manifold import Manifold, conj, dexp_inv, log, qmul


def transcribe(problem: Problem, key: str) -> Transcribed:
    if problem.ground_give:
        raise ValueError("ground_give: Hermite-Simpson holds contact points by their acceleration, with no give; "
                         "use bspline")
    figure = Figure.of(problem.model)
    phases = problem.phases
    per_phase = [2 * p.steps + 1 for p in phases]
    N = sum(per_phase)
    var, params, rows = Variables(), Parameters.of(problem), Rows()
    raw, V, A = var.add("q", figure.nq, N), var.add("v", figure.nv, N), var.add("a", figure.nv, N)
    manifold = Manifold.of(figure)  # quaternions: the variables divided by their norm, the norm held at 1
    Q = ca.horzcat(*[manifold.configuration(raw[:, c]) for c in range(N)]) if manifold.curved else raw
    U = var.add("u", figure.nu, N)
    mu, weights, rho = params["friction"], params["weights"], params["elastic_weight"]
    elastic = Elastic(var)
    T = params.durations(var, phases)
    inverse = assemble.inverse_dynamics(figure, problem, params)
    contacts = [[c for c in figure.contacts if c in p.contacts] for p in phases]
    pushing = [contacts[i] for i, n in enumerate(per_phase) for _ in range(n)]  # contact points at each node
    k_edges = edges_per_point(figure)
    F = var.add("contact_force", k_edges * sum(len(c) for c in pushing))
    impacts = [i for i in range(1, len(phases)) if phases[i].impact and set(contacts[i]) - set(contacts[i - 1])]
    L = var.add("impulse", k_edges * sum(len(contacts[i]) for i in impacts))

    nodes: list[Node] = []
    event_node: dict[NodeRef, int] = {}
    start, offset, column, impulse_at = ca.SX(0), 0, 0, 0
    for i in range(len(phases)):
        h = params.step(T, i)
        for j in range(per_phase[i]):
            c = column + j
            simpson = (1 if j in (0, per_phase[i] - 1) else 2) if j % 2 == 0 else 4
            size = k_edges * len(pushing[c])
            forces = contact_forces(figure, pushing[c], F[offset: offset + size], mu) if size else {}
            offset += size
            nodes.append(Node(i, j / 2, start + h * j / 2, Q[:, c], V[:, c], A[:, c], U[:, c], forces,
                              h * simpson / 6, tuple(contacts[i]), same_time_as_previous=(j == 0 and i > 0)))
            if j % 2 == 0:
                event_node[NodeRef(i, j // 2)] = c
        for j in range(0, per_phase[i] - 1, 2):  # the collocation defects of each interval
            k0, km, k1 = column + j, column + j + 1, column + j + 2
            if manifold.curved:
                _collocate_curved(rows, figure, manifold, Q, V, A, h, k0, km, k1)
                continue
            rows.add("collocation", ca.vertcat(
                Q[:, km] - (Q[:, k0] + Q[:, k1]) / 2 - h * (V[:, k0] - V[:, k1]) / 8,
                V[:, km] - (V[:, k0] + V[:, k1]) / 2 - h * (A[:, k0] - A[:, k1]) / 8,
                Q[:, k1] - Q[:, k0] - h * (V[:, k0] + 4 * V[:, km] + V[:, k1]) / 6,
                V[:, k1] - V[:, k0] - h * (A[:, k0] + 4 * A[:, km] + A[:, k1]) / 6), node=km,
                labels=[f"{kind} {name}" for kind, names in (("q mid", figure.coordinates),
                                                             ("v mid", figure.velocities), ("q", figure.coordinates),
                                                             ("v", figure.velocities))
                        for name in names])
        if i > 0:  # this phase starts where the previous one ended
            impulse = None
            if i in impacts:
                size = k_edges * len(contacts[i])
                impulse = contact_forces(figure, contacts[i], L[impulse_at: impulse_at + size], mu)
                impulse_at += size
            assemble.add_junction(rows, figure, nodes, column, impulse, inverse)
        hold_contacts(rows, figure, nodes, column, per_phase[i], contacts[i], contacts[i - 1] if i > 0 else [],
                      i in impacts, level=problem.contact_height == "zero", placed=i == 0 and start_given(problem))
        start, column = start + T[i], column + per_phase[i]

    if manifold.curved:
        for c in range(N):
            rows.add("quaternion_norm", manifold.gauge(raw[:, c]), node=c, labels=manifold.gauge_labels(figure))
    assemble.add_dynamics(rows, figure, nodes, inverse)
    assemble.add_declared(rows, figure, problem, params, nodes, event_node, elastic)
    params.done()
    f = assemble.objective(problem, figure, weights, nodes, T, elastic, rho)
    g, lbg, ubg, blocks, block_nodes = rows.build()
    x = var.vector()
    nlp = NLP(x=x, p=params.p, f=f, g=g, lbg=lbg, ubg=ubg, blocks=blocks, variables=dict(var.slices))
    samples = list(range(N))  # a phase boundary appears twice: the end of one phase, the start of the next
    node_times = ca.Function("node_times", [x, params.p], [ca.vertcat(*[n.t for n in nodes])])
    force_nodes = np.repeat(np.arange(N), [k_edges * len(c) for c in pushing]).astype(int)
    impulse_nodes = np.repeat([sum(per_phase[:i]) for i in impacts], [k_edges * len(contacts[i]) for i in impacts])
    first = np.repeat(np.concatenate([[0], np.cumsum(per_phase)[:-1]]), per_phase)  # each node's phase's first
    last = first + np.repeat(per_phase, per_phase) - 1
    column = np.arange(N)
    knot = (column - first) % 2 == 0

    per_node = [(var.index(b), column[None, :]) for b in ("q", "v", "a", "u")]
    per_node += [(np.arange(var.slices["contact_force"].start, var.slices["contact_force"].stop), force_nodes),
                 (np.arange(var.slices["impulse"].start, var.slices["impulse"].stop), impulse_nodes)]

    def reach(xv: np.ndarray, pv: np.ndarray) -> np.ndarray:
        """A knot's values shape the cubics on both its intervals, a midpoint's its own interval."""
        t = np.asarray(node_times(xv, pv)).ravel()
        lo = t[np.maximum(column - np.where(knot, 2, 1), first)]
        hi = t[np.minimum(column + np.where(knot, 2, 1), last)]
        return reach_of_variables(var.size, np.stack([lo, hi], axis=-1), per_node, elastic.rows)

    return Transcribed(
        key=key, method="hermite_simpson", nlp=nlp, parameters=params, nodes=nodes, samples=samples,
        trajectory=_trajectory(x, params.p, figure, [nodes[s] for s in samples]),
        node_times=node_times, durations=ca.Function("durations", [x, params.p], [T]),
        block_nodes=block_nodes, q_index=var.index("q"), u_index=var.index("u"),
        edge_index=np.concatenate([np.arange(var.slices[b].start, var.slices[b].stop)
                                   for b in ("contact_force", "impulse")]),
        duration_index=var.index("duration").ravel(),
        groups=rows.groups, elastic=elastic.rows,
        pack=lambda guess: pack_hermite_simpson(var, figure, problem, pushing, guess), reach=reach,
        variable_nodes=nodes_of_variables(var.size, per_node, elastic.rows),
    )


def start_given(problem: Problem) -> bool:
    """Whether a (hard) pose constraint gives the whole start state, every coordinate and velocity: then the
    first stance's points are where it puts them, and rows placing them there would repeat its rows."""
    coordinates, velocities = set(problem.model.coordinate_names()), set(problem.model.velocity_names())
    return any(c.type == "pose" and c.at == "start" and not c.elastic and set(c.q) == coordinates
               and set(c.v) == velocities for c in problem.constraints)


def _collocate_curved(rows: Rows, figure: Figure, manifold: Manifold, Q: ca.SX, V: ca.SX, A: ca.SX, h: ca.SX,
                      k0: int, km: int, k1: int) -> None:
    """One interval's defects with quaternions. Flat coordinates and free joints' positions as in the flat
    case with q' = G(q) v (a position's rate is R v, its body-frame velocity turned into the world). Each
    rotation in the chart at the interval's first knot, R = R_0 Exp(xi): xi(t_0) = 0, xi at the midpoint
    and the far knot are log(q_0* q), and xi' = J_r(xi)^-1 w; Hermite-Simpson holds on xi, three rows
    each where the quaternion has four components (its norm is the gauge row's)."""
    rate = figure.configuration_rate_function()
    qd0, qdm, qd1 = (rate(Q[:, k], V[:, k]) for k in (k0, km, k1))
    linear = [iq for iq, _ in manifold.flat] + [iq + k for iq, _, _ in manifold.positions for k in range(3)]
    mid, end, mid_labels, end_labels = [], [], [], []
    for iq in linear:
        mid.append(Q[iq, km] - (Q[iq, k0] + Q[iq, k1]) / 2 - h * (qd0[iq] - qd1[iq]) / 8)
        end.append(Q[iq, k1] - Q[iq, k0] - h * (qd0[iq] + 4 * qdm[iq] + qd1[iq]) / 6)
        mid_labels.append(f"q mid {figure.coordinates[iq]}")
        end_labels.append(f"q {figure.coordinates[iq]}")
    for iq, iv in manifold.rotations:
        q0 = Q[iq: iq + 4, k0]
        xm, x1 = log(qmul(conj(q0), Q[iq: iq + 4, km])), log(qmul(conj(q0), Q[iq: iq + 4, k1]))
        r0, rm, r1 = V[iv: iv + 3, k0], dexp_inv(xm, V[iv: iv + 3, km]), dexp_inv(x1, V[iv: iv + 3, k1])
        mid.append(xm - x1 / 2 - h * (r0 - r1) / 8)
        end.append(x1 - h * (r0 + 4 * rm + r1) / 6)
        names = manifold.tangent_names[iv: iv + 3]
        mid_labels += [f"q mid {n}" for n in names]
        end_labels += [f"q {n}" for n in names]
    rows.add("collocation", ca.vertcat(
        *mid, V[:, km] - (V[:, k0] + V[:, k1]) / 2 - h * (A[:, k0] - A[:, k1]) / 8,
        *end, V[:, k1] - V[:, k0] - h * (A[:, k0] + 4 * A[:, km] + A[:, k1]) / 6), node=km,
        labels=mid_labels + [f"v mid {n}" for n in figure.velocities] + end_labels
        + [f"v {n}" for n in figure.velocities])


def hold_contacts(rows: Rows, figure: Figure, nodes: list[Node], column: int, count: int, points: list[str],
                  before: list[str], impact: bool, *, level: bool = True,
                  held_by: Literal["acceleration", "position"] = "acceleration", give: float = 0.0,
                  anchors: dict[str, ca.SX] | None = None, placed: bool = False) -> None:
    """Arriving points at height 0 (`level`; else where the poses put them, and the first phase's
    points carried on from the start state, at rest from the second node on); at rest after
    touchdown: after an impact every stance point, after a soft landing the arriving ones
    (tangentially once per rigid group not already held). Then, at every later node of the stance,
    zero contact acceleration (Hermite-Simpson, whose velocities are variables tied to q by
    collocation), or (`held_by="position"`) the points where they were at the phase's first node: a
    spline's q between nodes is not tied to the nodes' accelerations, so zero acceleration at the
    nodes alone lets a foot drift between them; and at rest at the stance's last node (velocity
    rows at every node would over-determine a span per interval: a foot's 3 rows twice, on the
    planar biped's 9 new control points per node). `give` (m) lets a point held by position move
    vertically that far from where it was held: a soft ground's give. `anchors` carries where each
    point was held from one phase to the next, so that a point standing through several phases is
    held to one place (with a give, a new place per phase would let it sink by a give each time)."""
    if not points:
        return
    settle = not level and column == 0 and count > 1
    if settle:  # carried on from the start state as it is: a clip's feet on a soft ground still move by mm/s,
        column += 1  # so they come to rest by the next node (their acceleration is free at the start)
        count -= 1
    first = nodes[column]
    position, velocity = figure.contact_function()(first.q, first.v)
    arriving = [c for c in points if c not in before]
    if not figure.model.planar:  # a rigid link's points: the heights of three of them (force_layout)
        arriving = [c for c, axis in force_layout(figure, arriving) if axis == 1]
    for point in arriving if level and not placed else []:
        rows.add("contact_height", position[1, figure.contacts.index(point)], node=column, labels=[point])
    at_rest = force_layout(figure, points) if impact or settle else (
        [(c, 1) for c in arriving] + [(g[0], axis) for g in tangential_groups(figure, points) if set(g) <= set(arriving)
                                      for axis in tangential_axes(figure)])
    for point, axis in at_rest if not placed else []:
        rows.add("touchdown_velocity", velocity[axis, figure.contacts.index(point)], node=column,
                 labels=[f"{point}.{'xyz'[axis]}"])
    layout = force_layout(figure, points)
    if held_by == "position":
        anchors = {} if anchors is None else anchors
        for point in [c for c in anchors if c not in points or c not in before]:
            del anchors[point]  # lifted off
        for point in points:
            anchors.setdefault(point, position[:, figure.contacts.index(point)])
        for k in range(column + 1, column + count):
            p, v = figure.contact_function()(nodes[k].q, nodes[k].v)
            for point, axis in layout:
                i, label = figure.contacts.index(point), [f"{point}.{'xyz'[axis]}"]
                slack = give if axis == 1 else 0.0
                rows.add("contact_position", p[axis, i] - anchors[point][axis], -slack, slack, node=k, labels=label)
                if k == column + count - 1:  # at rest where the stance ends, too (else the spline's end slope
                    rows.add("liftoff_velocity", v[axis, i], node=k, labels=label)  # launches it for free)
        return
    for k in range(column, column + count):
        n = nodes[k]
        accel = figure.contact_acceleration_function()(n.q, n.v, n.a)
        for point, axis in layout:
            rows.add("contact_acceleration", accel[axis, figure.contacts.index(point)], node=k,
                     labels=[f"{point}.{'xyz'[axis]}"])

"""The seed's transcription: samples q_j at the knots, velocities and accelerations by finite
differences, the equations of motion at every knot.

  v_j = (q_{j+1} - q_{j-1}) / (h_l + h_r),   a_j = 2 / (h_l + h_r) ((q_{j+1} - q_j) / h_r - (q_j - q_{j-1}) / h_l)

with h_l, h_r the steps left and right of knot j (phases may have different steps). The first
and last knots need two ghost samples q_{-1} and q_{K}; as in the seed, a velocity given at the
start or the end is the one-sided difference to its ghost ((q_0 - q_{-1}) / h: at rest before
the interval), so the particle declared here is exactly the seed's problem.

Contact: a point is held at its landing spot (height 0, tangential position fixed) at every knot
of its stance, and also at the knot just after lift-off: it lifts off at rest, as in continuous
time (otherwise one knot's unbounded contact force could launch the figure, an impulse no floor
gives). Touchdown is an inelastic impact, which finite differences spread over the first stance
knot; a phase with `impact: false` holds the knot before touchdown too (a soft landing). Ghosts
next to a stance are held (at rest before and after the interval).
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
    force_layout,
    nodes_of_variables,
    tangential_axes,
    tangential_groups,
)
from physanim.spacetime.transcription.guess import pack_finite_differences
from physanim.spacetime.transcription.manifold import Manifold


def transcribe(problem: Problem, key: str) -> Transcribed:
    if problem.contact_height != "zero":
        raise ValueError("contact_height: finite differences hold contact points at height 0 only; use "
                         "hermite_simpson or bspline")
    if problem.ground_give:
        raise ValueError("ground_give: finite differences hold contact points with no give; use bspline")
    figure = Figure.of(problem.model)
    phases = problem.phases
    last = len(phases) - 1
    refs = [(i, k) for i, p in enumerate(phases) for k in range(p.steps + (1 if i == last else 0))]
    K = len(refs)
    var, params, rows = Variables(), Parameters.of(problem), Rows()
    raw = var.add("q", figure.nq, K + 2)  # column j + 1 is knot j; columns 0 and K + 1 are the ghosts
    manifold = Manifold.of(figure)  # quaternions: the variables divided by their norm, the norm held at 1
    Q = ca.horzcat(*[manifold.configuration(raw[:, j]) for j in range(K + 2)]) if manifold.curved else raw
    U = var.add("u", figure.nu, K)
    mu, weights, rho = params["friction"], params["weights"], params["elastic_weight"]
    elastic = Elastic(var)
    T = params.durations(var, phases)
    inverse = assemble.inverse_dynamics(figure, problem, params)

    # which contact points push at each knot: those of every phase the knot belongs to
    in_contact = []
    for i, k in refs:
        points = set(phases[i].contacts) | (set(phases[i - 1].contacts) if k == 0 and i > 0 else set())
        in_contact.append([c for c in figure.contacts if c in points])
    k_edges = edges_per_point(figure)
    F = var.add("contact_force", k_edges * sum(len(c) for c in in_contact))
    pinned = _pinned(figure.contacts, in_contact, [not phases[i].impact for i, _ in refs])

    h = [params.step(T, i) for i, _ in refs[:-1]]  # interval j (knot j to j + 1) lies in knot j's phase
    t = [ca.SX(0)]
    for hj in h:
        t.append(t[-1] + hj)
    nodes: list[Node] = [Node(0, -1, -h[0], Q[:, 0], ca.SX.zeros(figure.nv), None, None, {}, ca.SX(0), pinned[0])]
    offset = 0
    for j, (i, k) in enumerate(refs):
        hl, hr = (h[j - 1] if j > 0 else h[0]), (h[j] if j < K - 1 else h[-1])
        q_prev, q, q_next = Q[:, j], Q[:, j + 1], Q[:, j + 2]
        if manifold.curved:  # on the manifold: each interval at a constant body angular velocity (exp map)
            v, a, v_left, v_right = manifold.differences(q_prev, q, q_next, hl, hr)
            v_event = v_left if j == 0 else v_right if j == K - 1 else None
        else:
            v = (q_next - q_prev) / (hl + hr)
            a = 2 / (hl + hr) * ((q_next - q) / hr - (q - q_prev) / hl)
            v_event = (q - q_prev) / hl if j == 0 else (q_next - q) / hr if j == K - 1 else None
        size = k_edges * len(in_contact[j])
        forces = contact_forces(figure, in_contact[j], F[offset: offset + size], mu) if size else {}
        offset += size
        nodes.append(Node(i, k, t[j], q, v, a, U[:, j], forces, (hl + hr) / 2, pinned[j + 1], v_event))
    nodes.append(Node(last, phases[last].steps + 1, t[-1] + h[-1], Q[:, K + 1], ca.SX.zeros(figure.nv), None, None,
                      {}, ca.SX(0), pinned[K + 1]))

    if manifold.curved:
        for j in range(K + 2):
            rows.add("quaternion_norm", manifold.gauge(raw[:, j]), node=j, labels=manifold.gauge_labels(figure))
    _hold_contacts(rows, figure, nodes)
    assemble.add_dynamics(rows, figure, nodes, inverse)
    event_node = {NodeRef(i, k): j + 1 for j, (i, k) in enumerate(refs)}
    for i in range(last):  # a phase's end is the next phase's start
        event_node[NodeRef(i, phases[i].steps)] = event_node[NodeRef(i + 1, 0)]
    assemble.add_declared(rows, figure, problem, params, nodes, event_node, elastic)
    params.done()
    f = assemble.objective(problem, figure, weights, nodes, T, elastic, rho)
    g, lbg, ubg, blocks, block_nodes = rows.build()
    x = var.vector()
    nlp = NLP(x=x, p=params.p, f=f, g=g, lbg=lbg, ubg=ubg, blocks=blocks, variables=dict(var.slices))
    samples = list(range(1, K + 1))
    return Transcribed(
        key=key, method="finite_differences", nlp=nlp, parameters=params, nodes=nodes, samples=samples,
        trajectory=_trajectory(x, params.p, figure, [nodes[s] for s in samples]),
        node_times=ca.Function("node_times", [x, params.p], [ca.vertcat(*[n.t for n in nodes])]),
        durations=ca.Function("durations", [x, params.p], [T]),
        block_nodes=block_nodes, q_index=var.index("q"), u_index=var.index("u"),
        edge_index=np.arange(var.slices["contact_force"].start, var.slices["contact_force"].stop),
        duration_index=var.index("duration").ravel(),
        groups=rows.groups, elastic=elastic.rows,
        pack=lambda guess: pack_finite_differences(var, figure, problem, refs, in_contact, guess),
        variable_nodes=nodes_of_variables(var.size, [  # Q's column j is node j, knot j's u and forces node j + 1
            (var.index("q"), np.arange(K + 2)[None, :]), (var.index("u"), np.arange(1, K + 1)[None, :]),
            (np.arange(var.slices["contact_force"].start, var.slices["contact_force"].stop),
             np.repeat(np.arange(1, K + 1), [k_edges * len(c) for c in in_contact]))], elastic.rows),
    )


def _pinned(contacts: list[str], in_contact: list[list[str]], soft: list[bool]) -> list[tuple[str, ...]]:
    """Points held on the ground at each node (ghost, knots, ghost): stance knots and their neighbours."""
    K = len(in_contact)
    held: list[set[str]] = [set() for _ in range(K + 2)]
    for j, points in enumerate(in_contact):
        for c in points:
            # knot j is node j + 1; the next node is held too (lift-off at rest), the previous one when
            # it is the ghost before the start (at rest before the interval) or the landing is soft
            before = j == 0 or (soft[j] and c not in in_contact[j - 1])
            for node in (j, j + 1, j + 2) if before else (j + 1, j + 2):
                held[node].add(c)
    return [tuple(c for c in contacts if c in s) for s in held]


def _hold_contacts(rows: Rows, figure: Figure, nodes: list[Node]) -> None:
    """Height 0 at every held node; the tangential position of each rigid group fixed from the node
    after the one where its first point was first held (that node chooses the landing spot)."""
    if not figure.model.planar:
        return _hold_contacts_3d(rows, figure, nodes)
    anchor: dict[str, int] = {}
    for k, n in enumerate(nodes):
        position = figure.contact_function()(n.q, ca.SX.zeros(figure.nv))[0] if n.pinned else None
        for point in n.pinned:
            rows.add("contact_height", position[1, figure.contacts.index(point)], node=k, labels=[point])
        for group in tangential_groups(figure, list(n.pinned)):
            held = [c for c in group if c in anchor]
            if not held:
                continue
            point = min(held, key=lambda c: anchor[c])  # the point held longest carries the group
            i = figure.contacts.index(point)
            ref = figure.contact_function()(nodes[anchor[point]].q, ca.SX.zeros(figure.nv))[0]
            for axis in tangential_axes(figure):
                rows.add("contact_slip", position[axis, i] - ref[axis, i], node=k, labels=[f"{point}.{'xyz'[axis]}"])
        anchor = {c: anchor.get(c, k) for c in n.pinned}


def _hold_contacts_3d(rows: Rows, figure: Figure, nodes: list[Node]) -> None:
    """In 3D, a link's held points by as many rows as it loses freedoms (`force_layout`: a foot flat on four
    points, six rows, not twelve): the normal components at height 0, the tangential ones where they were
    at the node after the point was first held."""
    anchor: dict[str, int] = {}
    for k, n in enumerate(nodes):
        if not n.pinned:
            anchor = {}
            continue
        position = figure.contact_function()(n.q, ca.SX.zeros(figure.nv))[0]
        for point, axis in force_layout(figure, list(n.pinned)):
            i, label = figure.contacts.index(point), [f"{point}.{'xyz'[axis]}"]
            if axis == 1:
                rows.add("contact_height", position[1, i], node=k, labels=[point])
            elif point in anchor:
                ref = figure.contact_function()(nodes[anchor[point]].q, ca.SX.zeros(figure.nv))[0]
                rows.add("contact_slip", position[axis, i] - ref[axis, i], node=k, labels=label)
        anchor = {c: anchor.get(c, k) for c in n.pinned}


def _trajectory(x: ca.SX, p: ca.SX, figure: Figure, samples: list[Node]) -> ca.Function:
    zeros3 = ca.SX.zeros(3)
    force = ca.horzcat(*[ca.vertcat(*[s.forces.get(c, zeros3) for c in figure.contacts]) for s in samples]) \
        if figure.contacts else ca.SX(0, len(samples))
    return ca.Function("trajectory", [x, p], [
        ca.horzcat(*[s.t for s in samples]), ca.horzcat(*[s.q for s in samples]),
        ca.horzcat(*[s.v for s in samples]), ca.horzcat(*[s.a for s in samples]),
        ca.horzcat(*[s.u for s in samples]), force], ["x", "p"], ["t", "q", "v", "a", "u", "force"])

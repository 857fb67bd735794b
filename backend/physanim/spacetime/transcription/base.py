"""What every transcription shares: named variable blocks, named constraint rows, the parameter
vector, the nodes where the equations hold, and the transcribed result (`Transcribed`).

A node is a point in time where a transcription has (expressions for) q, v, a, the torques and
the contact forces: finite differences put one at each knot, Hermite-Simpson one at each knot
and one at each interval's midpoint. The constraints and objectives that do not depend on the
scheme are written once over nodes (assemble.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from physanim.dynamics.figure import Figure
from physanim.spacetime.nlp import NLP, ConstraintBlock
from physanim.spacetime.problem import Problem
from physanim.spacetime.transcription.splines import SplineLayout


class Variables:
    """Decision variables allocated in named blocks; their slices of x are the NLP's named views."""

    def __init__(self) -> None:
        self._blocks: list[ca.SX] = []
        self.size = 0
        self.slices: dict[str, slice] = {}
        self._shapes: dict[str, tuple[int, int]] = {}

    def add(self, name: str, rows: int, cols: int = 1) -> ca.SX:
        sym = ca.SX.sym(name, rows, cols)
        self.slices[name] = slice(self.size, self.size + rows * cols)
        self._shapes[name] = (rows, cols)
        self.size += rows * cols
        self._blocks.append(sym)
        return sym

    def index(self, name: str) -> np.ndarray:
        """Positions in x of block `name`, shaped like the block (rows x cols, column-major storage)."""
        rows, cols = self._shapes[name]
        return np.arange(self.slices[name].start, self.slices[name].stop).reshape(cols, rows).T

    def vector(self) -> ca.SX:
        return ca.vertcat(*[ca.vec(b) for b in self._blocks])


class Parameters:
    """The NLP's parameter vector as named blocks of symbols: a transcription takes each by its name
    (`params["friction"]`), and `pack` lays a problem's values out in the same order, so no two files
    share an order by convention. Every block must be used once (an unused one is a forgotten value)."""

    def __init__(self, sizes: dict[str, int]):
        self.slices: dict[str, slice] = {}
        start = 0
        for name, size in sizes.items():
            self.slices[name] = slice(start, start + size)
            start += size
        self.p = ca.SX.sym("p", start)
        self._used: set[str] = set()

    @classmethod
    def of(cls, problem: Problem, **constants: int) -> Parameters:
        """The problem's named values, each phase's 1 / steps, and blocks of the given sizes for constants the
        transcription itself fixes (a spline's basis weights). Constants are parameters so that equal nodes share
        one compiled template: with h = T / steps folded in, every step count and every phase of another step
        compiled its own (a 3D figure's dynamics took gcc minutes each)."""
        return cls({name: len(values) for name, values in problem.parameter_values().items()}
                   | {"step_fractions": len(problem.phases)} | constants)

    def __getitem__(self, name: str) -> ca.SX:
        self._used.add(name)
        return self.p[self.slices[name]]

    def pack(self, values: dict[str, list[float]]) -> np.ndarray:
        """The parameter vector of these values (a problem's parameter_values(), of this structure)."""
        if set(values) != set(self.slices):
            raise ValueError(f"parameters {sorted(values)} do not match this transcription's {sorted(self.slices)}")
        p = np.zeros(self.p.numel())
        for name, view in self.slices.items():
            p[view] = values[name]
        return p

    def step(self, T: ca.SX, phase: int) -> ca.SX:
        """The time step of a phase, its duration T[phase] times the parameter 1 / steps."""
        return T[phase] * self["step_fractions"][phase]

    def durations(self, var: Variables, phases: list) -> ca.SX:  # noqa: ANN001
        """Phase durations: a variable for each free one, a given one's parameter otherwise (in phase order)."""
        free = var.add("duration", sum(1 for p in phases if p.free))
        given = self["durations"]
        out, i, j = [], 0, 0
        for p in phases:
            if p.free:
                out.append(free[i])
                i += 1
            else:
                out.append(given[j])
                j += 1
        return ca.vertcat(*out)

    def done(self) -> None:
        unused = sorted(set(self.slices) - self._used)
        if unused:
            raise RuntimeError(f"the transcription never used the parameters {unused}")


@dataclass
class ElasticRow:
    """Slack variables that let a row of an elastic constraint be violated, at a cost."""

    block: str
    label: str
    node: int | None
    index: list[int]  # positions in x of its slacks (>= 0)


class Elastic:
    """Slacks for elastic rows: an equality r = 0 becomes r + s+ - s- = 0, an inequality r >= 0
    becomes r + s >= 0; the objective pays the elastic weight per unit of slack (an exact l1 penalty)."""

    def __init__(self, var: Variables):
        self._var = var
        self.rows: list[ElasticRow] = []
        self.slacks: list[ca.SX] = []

    def slack(self, block: str, label: str, node: int | None, sides: int) -> ca.SX:
        name = f"elastic{len(self.rows)}"
        s = self._var.add(name, sides)
        self.rows.append(ElasticRow(block, label, node, list(range(self._var.slices[name].start,
                                                                     self._var.slices[name].stop))))
        self.slacks.append(s)
        return s

    def equality(self, block: str, label: str, node: int | None) -> ca.SX:
        s = self.slack(block, label, node, 2)
        return s[0] - s[1]

    def cost(self) -> ca.SX:
        return sum(ca.sum1(s) for s in self.slacks) if self.slacks else ca.SX(0)


@dataclass
class _Block:
    sizes: list[int] = field(default_factory=list)
    exprs: list[ca.SX] = field(default_factory=list)
    lower: list[np.ndarray] = field(default_factory=list)
    upper: list[np.ndarray] = field(default_factory=list)
    nodes: list[np.ndarray] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)


class Rows:
    """Constraint rows gathered by name, so that each name becomes one contiguous ConstraintBlock."""

    def __init__(self) -> None:
        self._blocks: dict[str, _Block] = {}

    def add(self, name: str, expr: ca.SX, lower: float = 0.0, upper: float = 0.0, *, node: int | None = None,
            labels: list[str] | None = None) -> None:
        expr = ca.vec(ca.SX(expr))
        m = int(expr.numel())
        if m == 0:
            return
        block = self._blocks.setdefault(name, _Block())
        block.sizes.append(m)
        block.exprs.append(expr)
        block.lower.append(np.full(m, lower, dtype=float))
        block.upper.append(np.full(m, upper, dtype=float))
        block.nodes.append(np.full(m, -1 if node is None else node))
        block.labels += labels if labels is not None else [""] * m

    def build(self) -> tuple[ca.SX, np.ndarray, np.ndarray, list[ConstraintBlock], dict[str, np.ndarray]]:
        """g, lbg, ubg, the named blocks and each row's node; `groups` then lists the rows of each add()."""
        g, lbg, ubg, blocks, nodes, row = [], [], [], [], {}, 0
        self.groups: list[tuple[int, int]] = []
        for name, b in self._blocks.items():
            size = sum(b.sizes)
            at = row
            for m in b.sizes:
                self.groups.append((at, at + m))
                at += m
            labels = tuple(b.labels) if any(b.labels) else None
            blocks.append(ConstraintBlock(name, row, row + size, None, labels))
            nodes[name] = np.concatenate(b.nodes)
            g += b.exprs
            lbg += b.lower
            ubg += b.upper
            row += size
        return (ca.vertcat(*g) if g else ca.SX(0, 1), np.concatenate(lbg) if lbg else np.zeros(0),
                np.concatenate(ubg) if ubg else np.zeros(0), blocks, nodes)


@dataclass
class Node:
    """A point in time with the motion's quantities there, as expressions of the variables."""

    phase: int
    knot: float  # position in the phase: 0 .. steps, midpoints at k + 0.5 (finite differences' ghosts: -1, steps + 1)
    t: ca.SX
    q: ca.SX
    v: ca.SX  # the velocity the dynamics use
    a: ca.SX | None  # None where no equation of motion holds (a ghost sample)
    u: ca.SX | None
    forces: dict[str, ca.SX]  # contact point -> world force (3) on it, for the points pushing here
    weight: ca.SX  # quadrature weight of this node in time integrals (s)
    pinned: tuple[str, ...]  # contact points whose position is held on the ground here
    v_event: ca.SX | None = None  # the velocity constraints at events use (finite differences: one-sided at ends)
    same_time_as_previous: bool = False  # a phase's first node repeating the previous phase's last instant

    @property
    def event_velocity(self) -> ca.SX:
        return self.v if self.v_event is None else self.v_event


def tangential_groups(figure: Figure, points: list[str]) -> list[list[str]]:
    """Points whose tangential motion is one: a planar model's points on one rigid body lie on the
    line y = 0 when in contact, so their x positions move together and their tangential forces
    act alike (more rows would be redundant, more forces an indeterminate squeeze). In 3D, each
    point is its own group."""
    if not figure.model.planar:
        return [[p] for p in points]
    groups: dict[str, list[str]] = {}
    for p in points:
        groups.setdefault(figure.contact_body[p], []).append(p)
    return list(groups.values())


def tangential_axes(figure: Figure) -> tuple[int, ...]:
    return (0,) if figure.model.planar else (0, 2)


def force_layout(figure: Figure, points: list[str]) -> list[tuple[str, int]]:
    """The components of contact force (and of contact kinematics) used for these points:
    (point, world axis): the normal (y) at every point, the tangential ones once per group.

    In 3D, the points held on one rigid link are held by as many rows as the link loses freedoms, no
    more (repeated rows stall IPOPT): the first point in all three axes, the second in y and in the
    tangential axis across the line between them (the one along which they are nearer, in the link's
    frame), the first point off that line in y; the others follow (a foot flat on four points: 6 rows)."""
    if figure.model.planar:
        return [(p, 1) for p in points] + [(g[0], axis) for g in tangential_groups(figure, points)
                                           for axis in tangential_axes(figure)]
    sites = {c.name: c for c in figure.articulation.contacts}
    by_link: dict[int, list[str]] = {}
    for p in points:
        by_link.setdefault(sites[p].link, []).append(p)
    out: list[tuple[str, int]] = []
    for group in by_link.values():
        first = np.asarray(sites[group[0]].point)
        out += [(group[0], 1), (group[0], 0), (group[0], 2)]
        if len(group) == 1:
            continue
        line = np.asarray(sites[group[1]].point) - first
        out += [(group[1], 1), (group[1], 0 if abs(line[0]) < abs(line[2]) else 2)]
        for p in group[2:]:
            if np.linalg.norm(np.cross(line, np.asarray(sites[p].point) - first)) > 1e-9:
                out.append((p, 1))
                break
    return out


def edges_per_point(figure: Figure) -> int:
    """Contact force variables per point: the edges of its (linearized) friction cone."""
    return 2 if figure.model.planar else 4


def contact_forces(figure: Figure, points: list[str], edges: ca.SX, mu: ca.SX) -> dict[str, ca.SX]:
    """World force on each point from non-negative weights on the edges of the friction cone.

    Planar: each point pushes along (mu, 1) and (-mu, 1), so f_n = e1 + e2 >= 0 and
    |f_t| <= mu f_n hold by the bounds e >= 0 alone (no inequality rows, nothing degenerate
    when a point stops pushing); a rigid group's tangential force acts at its first point
    (same line of action). 3D: a four-sided pyramid per point, (+-mu, 1, 0) and (0, 1, +-mu).
    """
    e = ca.vertsplit(edges)
    k = edges_per_point(figure)
    out = {}
    if figure.model.planar:
        for group in tangential_groups(figure, points):
            tangential = 0
            for p in group:
                i = points.index(p) * k
                out[p] = [0, e[i] + e[i + 1], 0]
                tangential += mu * (e[i] - e[i + 1])
            out[group[0]][0] = tangential
    else:
        for j, p in enumerate(points):
            i = j * k
            out[p] = [mu * (e[i] - e[i + 1]), e[i] + e[i + 1] + e[i + 2] + e[i + 3], mu * (e[i + 2] - e[i + 3])]
    return {p: ca.vertcat(*f) for p, f in out.items()}


def reach_of_variables(size: int, node_reach: np.ndarray, at_nodes: list[tuple[np.ndarray, np.ndarray]],
                       elastic: list[ElasticRow]) -> np.ndarray:
    """(size, 2): the time interval (s) each variable of x moves the motion on. node_reach (N, 2) is each
    node's; at_nodes pairs positions in x with the node each belongs to; an elastic row's slacks reach as
    far as its node. Everything else (durations, rows over the whole motion) reaches everywhere."""
    out = np.tile([-np.inf, np.inf], (size, 1))
    for index, node in at_nodes:
        index, node = np.broadcast_arrays(np.asarray(index, dtype=int), np.asarray(node, dtype=int))
        out[index.ravel()] = node_reach[node.ravel()]
    for row in elastic:
        if row.node is not None:
            out[row.index] = node_reach[row.node]
    return out


def nodes_of_variables(size: int, at_nodes: list[tuple[np.ndarray, np.ndarray]],
                       elastic: list[ElasticRow]) -> np.ndarray:
    """(size,): the node of each variable of x (at_nodes pairs positions in x with their nodes; an elastic
    row's slacks belong to its node); -1 for the others (durations, rows over the whole motion)."""
    out = np.full(size, -1, dtype=int)
    for index, node in at_nodes:
        index, node = np.broadcast_arrays(np.asarray(index, dtype=int), np.asarray(node, dtype=int))
        out[index.ravel()] = node.ravel()
    for row in elastic:
        if row.node is not None:
            out[row.index] = row.node
    return out


def inside_window(reach: np.ndarray, t0: float, t1: float, eps: float = 1e-9) -> np.ndarray:
    """Which variables a window [t0, t1] may change: those whose reach lies within it (an instant on
    the window's edge stays fixed, so q and v there are the earlier motion's)."""
    lo, hi = reach[:, 0], reach[:, 1]
    within = (lo >= t0 - eps) & (hi <= t1 + eps)
    return within & ((hi - lo > eps) | ((lo > t0 + eps) & (hi < t1 - eps)))


@dataclass
class Transcribed:
    """A problem structure transcribed to an NLP, with what is needed to read its solutions."""

    key: str
    method: str
    nlp: NLP
    parameters: Parameters  # the named blocks of the NLP's parameter vector
    nodes: list[Node]
    samples: list[int]  # indices of the nodes where the equations of motion hold, in time order (a phase
    # boundary twice in Hermite-Simpson: the end of one phase, then the start of the next)
    trajectory: ca.Function  # (x, p) -> t, q, v, a, u, force (3 n_contacts) at the samples
    node_times: ca.Function  # (x, p) -> time of every node
    durations: ca.Function  # (x, p) -> duration of every phase
    block_nodes: dict[str, np.ndarray]  # node index of each row of each block (-1: none)
    q_index: np.ndarray  # (nq, n) positions in x of coordinate variables
    u_index: np.ndarray  # (nu, n) positions in x of torque variables
    edge_index: np.ndarray  # positions in x of the contact forces' cone-edge weights (all >= 0)
    duration_index: np.ndarray  # positions in x of the free phase durations, in phase order
    pack: Callable[..., np.ndarray]  # initial guess -> x0 (see guess.py)
    groups: list[tuple[int, int]] = field(default_factory=list)  # rows of g written together (one node's, say)
    elastic: list[ElasticRow] = field(default_factory=list)
    constants: dict[str, list[float]] = field(default_factory=dict)  # parameter blocks the transcription fixes
    layout: SplineLayout | None = None  # the spline spaces of a control-point transcription
    reach: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None  # (x, p) -> (n_variables, 2): the
    # time interval (s) each variable moves the motion on; a spacetime window frees those inside it
    variable_nodes: np.ndarray | None = None  # (n_variables,) the node each variable belongs to, in time order
    # (-1: the whole motion's, a free duration); what a staged layout orders x by (spacetime/stages.py)

    def parameter_vector(self, problem: Problem) -> np.ndarray:
        """The NLP's parameter vector for this problem's values."""
        fractions = [1.0 / p.steps for p in problem.phases]
        return self.parameters.pack(problem.parameter_values() | {"step_fractions": fractions} | self.constants)

    def timed_blocks(self, x: np.ndarray, p: np.ndarray) -> list[ConstraintBlock]:
        """The NLP's blocks with each row's time (s) at the solution x."""
        times = np.asarray(self.node_times(x, p)).ravel()
        out = []
        for b in self.nlp.blocks:
            nodes = self.block_nodes[b.name]
            t = None if np.all(nodes < 0) else np.where(nodes >= 0, times[np.maximum(nodes, 0)], np.nan)
            out.append(ConstraintBlock(b.name, b.start, b.stop, t, b.labels))
        return out

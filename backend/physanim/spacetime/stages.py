"""A transcribed NLP laid out in stages, as optimal-control solvers (Fatrop) need it.

A structure-exploiting solver factors the KKT system stage by stage (a Riccati recursion), in time
linear in the number of stages, but only for problems of the form

    stage k: variables (x_k, u_k); rows x_{k+1} = F_k(x_k, u_k) (the gap); path rows h_k(x_k, u_k);
    objective sum_k l_k(x_k, u_k).

A transcription's rows couple neighbouring nodes (a collocation defect holds knot, midpoint and next
knot; a finite difference three samples) and the free durations couple everything. We lay it out
without changing its optimum: each node is a stage, its own variables are the stage's controls (the
NLP's own symbols), each row group and each term of the objective belongs to the latest stage it
touches, and a variable an earlier stage owns is carried to the later stages that use it as a state:
a copy c with gap rows c_{k+1} = c_k (c_{j+1} = y at its owner j). Globals (a free duration) are
owned by stage 0 and carried as constant states. The states are exactly what later stages need
(Hermite-Simpson: the previous knot's and midpoint's q, v, a; finite differences: two samples of q).

Copies are free variables; the bounds stay on the originals. `Staged` maps values between the
layouts: x, the bounds, the multipliers of the original rows (the gap rows' are the staged
solver's own, kept for its warm starts).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from physanim.spacetime.nlp import NLP


@dataclass
class Staged:
    x: ca.SX  # staged variables: x_0, u_0, x_1, u_1, ...
    g: ca.SX  # per stage: the gap rows to the next stage, then the stage's path rows
    f: ca.SX
    p: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray
    nx: list[int]
    nu: list[int]
    ng: list[int]
    source: np.ndarray  # (staged n,) the original variable each staged variable is or carries
    copy: np.ndarray  # (staged n,) True for carried copies (states)
    row: np.ndarray  # (staged m,) the original row of each staged row, -1 for gap rows

    @property
    def n_variables(self) -> int:
        return int(self.x.numel())

    @property
    def stages(self) -> int:
        return len(self.nx)

    def x_of(self, x: np.ndarray) -> np.ndarray:
        """Staged values of original values x."""
        return np.asarray(x, float)[self.source]

    def original_x(self, xs: np.ndarray, size: int) -> np.ndarray:
        out = np.zeros(size)
        out[self.source[~self.copy]] = xs[~self.copy]
        return out

    def bounds(self, lbx: np.ndarray, ubx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = lbx[self.source].astype(float), ubx[self.source].astype(float)
        lo[self.copy], hi[self.copy] = -np.inf, np.inf
        return lo, hi

    def original_rows(self, lam_gs: np.ndarray, size: int) -> np.ndarray:
        out = np.zeros(size)
        mine = self.row >= 0
        out[self.row[mine]] = lam_gs[mine]
        return out

    def staged_rows(self, lam_g: np.ndarray, gaps: np.ndarray | None = None) -> np.ndarray:
        """Staged row values of original row values; the gap rows' from `gaps` (else 0)."""
        out = np.zeros(self.row.size)
        mine = self.row >= 0
        out[mine] = np.asarray(lam_g, float)[self.row[mine]]
        if gaps is not None and gaps.size == int(np.sum(~mine)):
            out[~mine] = gaps
        return out

    def gaps(self, lam_gs: np.ndarray) -> np.ndarray:
        return lam_gs[self.row < 0]

    def original_bound_multipliers(self, lam_xs: np.ndarray, size: int) -> np.ndarray:
        return self.original_x(lam_xs, size)


def _terms(f: ca.SX, x: ca.SX) -> list[ca.SX]:
    """The objective as a list of terms whose sum it is (sums split, constant factors distributed)."""
    out, stack = [], [(f, ca.SX(1))]
    while stack:
        e, factor = stack.pop()
        if e.is_op(ca.OP_ADD):
            stack += [(e.dep(0), factor), (e.dep(1), factor)]
        elif e.is_op(ca.OP_SUB):
            stack += [(e.dep(0), factor), (e.dep(1), -factor)]
        elif e.is_op(ca.OP_NEG):
            stack.append((e.dep(0), -factor))
        elif e.is_op(ca.OP_MUL) and not ca.depends_on(e.dep(0), x):
            stack.append((e.dep(1), factor * e.dep(0)))
        elif e.is_op(ca.OP_MUL) and not ca.depends_on(e.dep(1), x):
            stack.append((e.dep(0), factor * e.dep(1)))
        elif not e.is_zero():
            out.append(factor * e)
    return out


def _columns(pattern: ca.Sparsity) -> list[np.ndarray]:
    """The columns of each row of a sparsity pattern."""
    rows, cols = pattern.get_triplet()
    rows, cols = np.asarray(rows, int), np.asarray(cols, int)
    order = np.argsort(rows, kind="stable")
    bounds = np.searchsorted(rows[order], np.arange(pattern.size1() + 1))
    return [cols[order][bounds[i]:bounds[i + 1]] for i in range(pattern.size1())]


def stage(nlp: NLP, groups: list[tuple[int, int]], variable_nodes: np.ndarray) -> Staged:
    """The staged layout of an NLP whose variables belong to nodes (-1: global), a stage per node."""
    nodes = np.asarray(variable_nodes, int)
    used = np.unique(nodes[nodes >= 0])
    owner = np.where(nodes >= 0, np.searchsorted(used, np.maximum(nodes, 0)), 0)  # the stage of each variable
    S = max(1, used.size)
    rows_of = _columns(ca.jacobian_sparsity(nlp.g, nlp.x))
    terms = _terms(nlp.f, nlp.x)
    terms_of = _columns(ca.jacobian_sparsity(ca.vertcat(*terms), nlp.x)) if terms else []

    group_stage = [int(max((owner[c].max() for c in rows_of[a:b] if c.size), default=0)) for a, b in groups]
    term_stage = [int(owner[c].max()) if c.size else 0 for c in terms_of]
    need = np.full(nlp.x.numel(), -1)  # the last stage that uses each variable
    for (a, b), s in zip(groups, group_stage, strict=True):
        for c in rows_of[a:b]:
            need[c] = np.maximum(need[c], s)
    for c, s in zip(terms_of, term_stage, strict=True):
        need[c] = np.maximum(need[c], s)
    carried = [np.flatnonzero((owner < s) & (need >= s)) for s in range(S)]  # the states of each stage
    own = [np.flatnonzero(owner == s) for s in range(S)]

    states = [ca.SX.sym(f"carried{s}", c.size) for s, c in enumerate(carried)]
    xs, source, copy, g, lbg, ubg, row, nx, nu, ng = [], [], [], [], [], [], [], [], [], []
    stage_groups: list[list[int]] = [[] for _ in range(S)]
    for k, s in enumerate(group_stage):
        stage_groups[s].append(k)
    stage_terms: list[list[ca.SX]] = [[] for _ in range(S)]
    for term, s in zip(terms, term_stage, strict=True):
        stage_terms[s].append(term)
    f = ca.SX(0)
    for s in range(S):
        xs += [states[s], nlp.x[own[s].tolist()]]
        source += [carried[s], own[s]]
        copy += [np.ones(carried[s].size, bool), np.zeros(own[s].size, bool)]
        nx.append(int(carried[s].size))
        nu.append(int(own[s].size))
        here = [nlp.x[i] for i in carried[s]]
        if s + 1 < S:  # the gap: the next stage's copies of what this stage owns or carries
            mine = {int(i): j for j, i in enumerate(carried[s])}
            nxt = carried[s + 1]
            value = [states[s][mine[int(i)]] if owner[i] < s else nlp.x[int(i)] for i in nxt]
            g.append(states[s + 1] - ca.vertcat(*value) if nxt.size else ca.SX(0, 1))
            lbg.append(np.zeros(nxt.size))
            ubg.append(np.zeros(nxt.size))
            row.append(np.full(nxt.size, -1))
        rows = np.concatenate([np.arange(*groups[k]) for k in stage_groups[s]]) if stage_groups[s] else \
            np.zeros(0, int)
        path = nlp.g[rows.tolist()] if rows.size else ca.SX(0, 1)
        cost = ca.vertcat(*stage_terms[s]) if stage_terms[s] else ca.SX(0, 1)
        if here:
            path, cost = ca.substitute([path, cost], [ca.vertcat(*here)], [states[s]])
        g.append(path)
        lbg.append(nlp.lbg[rows])
        ubg.append(nlp.ubg[rows])
        row.append(rows)
        ng.append(int(rows.size))
        f += ca.sum1(cost)
    return Staged(x=ca.vertcat(*xs), g=ca.vertcat(*g), f=f, p=nlp.p, lbg=np.concatenate(lbg), ubg=np.concatenate(ubg),
                  nx=nx, nu=nu, ng=ng, source=np.concatenate(source).astype(int), copy=np.concatenate(copy),
                  row=np.concatenate(row).astype(int))

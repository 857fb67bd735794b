"""Solving a declared problem: its transcription and solvers built once per structure, then
solved with this problem's values (parameters and bounds), cold or warm-started.

While IPOPT solves, a watched solve (a `report` given) reports its current iterate every few iterations
(`iterate_sampler`: the sample times and coordinates the Motion will have, no forces), which a job streams.

A warm start (WarmStart) is what an earlier solution of the same structure leaves: its primal
and dual values seed IPOPT (warm_start_init_point; smaller bound pushes or a small initial
barrier made it slower on the jump), so moving a target re-solves in fewer iterations. The job
store keeps it beside the job's result, not inside the Motion.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass, replace
from typing import Any, Literal

import casadi as ca
import numpy as np
from pydantic import BaseModel, Field
from scipy import sparse

from physanim import cache
from physanim.motion import ViolatedConstraint
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime.bounds import variable_bounds
from physanim.spacetime.fatrop import FatropSolver, fatrop_refusal
from physanim.spacetime.ipopt import IpoptSolver, SampleFn
from physanim.spacetime.nlp import SolveResult, violated_constraints
from physanim.spacetime.problem import Problem
from physanim.spacetime.sqp import SeedSQP, SeedSQPError
from physanim.spacetime.stages import Staged, stage
from physanim.spacetime.structured import structured_derivatives
from physanim.spacetime.transcription import (
    Guess,
    SplineLayout,
    Transcribed,
    TranscriptionName,
    default_guess,
    structure_key,
    transcribe,
)
from physanim.spacetime.transcription.base import inside_window

SolverName = Literal["ipopt", "seed-sqp", "fatrop"]
COLD_OPTIONS = {"tol": 1e-8, "acceptable_tol": 1e-6, "constr_viol_tol": 1e-9, "mu_strategy": "adaptive",
         "mumps_pivot_order": 0}  # AMD: fewer iterations and faster factorizations than the default here
WARM_OPTIONS = COLD_OPTIONS | {"warm_start_init_point": "yes"}
WINDOW_OPTIONS = WARM_OPTIONS | {"bound_relax_factor": 0.0}  # IPOPT relaxes bounds by 1e-8 (relative) by
# default, which moves the variables a window holds fixed by as much; a window keeps them as they were
PREPARED = 8  # built structures kept per process


class WarmStart(BaseModel):
    """An earlier solution's primal and dual values, for a solve of the same structure; or its primal
    values alone, for a problem whose variables are laid out alike (a constraint added: a keyframe)."""

    structure: str = Field(description="the structure key of the problem it solved")
    transcription: str
    variables: str = Field(default="", description="the layout of its variables (names and sizes), a key")
    x: list[float]
    lam_x: list[float]
    lam_g: list[float]


class Prepared:
    """One structure's transcription and its solvers (each built on first use, per iteration limit)."""

    def __init__(self, tr: Transcribed):
        self.transcribed = tr
        self._ipopt: dict[tuple[bool, int, bool], IpoptSolver] = {}
        self._sqp: SeedSQP | None = None
        self._fatrop: dict[tuple[bool, int], FatropSolver] = {}
        self._staged: Staged | None = None
        self._derivatives: dict | None = None
        self._sparsity: sparse.csc_matrix | None = None

    def ipopt(self, warm: bool, max_iterations: int = 500, window: bool = False) -> IpoptSolver:
        key = (warm, max_iterations, window)
        if key not in self._ipopt:
            options = WINDOW_OPTIONS if window else WARM_OPTIONS if warm else COLD_OPTIONS
            options = options | {"max_iter": max_iterations}
            self._ipopt[key] = IpoptSolver(self.transcribed.nlp, options, self.derivatives())
        return self._ipopt[key]

    def derivatives(self) -> dict:
        """IPOPT's derivative functions from the compiled templates (spacetime/structured.py), built once."""
        if self._derivatives is None:
            self._derivatives = structured_derivatives(self.transcribed.nlp, self.transcribed.groups)
        return self._derivatives

    def fatrop(self, warm: bool, max_iterations: int = 500) -> FatropSolver:
        """Fatrop on the staged layout (spacetime/stages.py), built on first use."""
        tr = self.transcribed
        if tr.variable_nodes is None:
            raise ValueError(f"solver fatrop: the {tr.method} transcription cannot be laid out in stages (its "
                             "variables do not belong to nodes); use ipopt")
        if self._staged is None:
            self._staged = stage(tr.nlp, tr.groups, tr.variable_nodes)
        key = (warm, max_iterations)
        if key not in self._fatrop:
            self._fatrop[key] = FatropSolver(self._staged, tr.nlp, warm=warm, max_iterations=max_iterations)
        return self._fatrop[key]

    def rows_of_columns(self) -> sparse.csc_matrix:
        """The constraint Jacobian's sparsity (rows x variables), built once per structure."""
        if self._sparsity is None:
            pattern = ca.jacobian_sparsity(self.transcribed.nlp.g, self.transcribed.nlp.x)
            rows, cols = pattern.get_triplet()
            self._sparsity = sparse.csc_matrix((np.ones(len(rows), bool), (rows, cols)), shape=pattern.shape)
        return self._sparsity

    def sqp(self) -> SeedSQP:
        if self._sqp is None:
            self._sqp = SeedSQP(self.transcribed.nlp)
        return self._sqp


def prepared_structure(problem: Problem, transcription: TranscriptionName = "hermite_simpson",
                       layout: SplineLayout | None = None) -> Prepared:
    """This problem structure's transcription, kept in this process; its solvers are built on first use."""
    return cache.memo("spacetime.prepared", structure_key(problem, transcription, layout),
                      lambda: Prepared(transcribe(problem, transcription, layout)), size=PREPARED)


def prepare(problem: Problem, transcription: TranscriptionName = "hermite_simpson", solver: SolverName = "ipopt",
            max_iterations: int = 500, layout: SplineLayout | None = None) -> Prepared:
    """The built transcription and every solver a job of this structure may use (the cold one for a first solve,
    the warm one for re-solves after an edit), kept in this process: what the zygote builds for later jobs. A
    solve builds only the one it uses (the warm IPOPT instance is 0.2 s of a new jump structure's build)."""
    prepared = prepared_structure(problem, transcription, layout)
    if solver in ("ipopt", "fatrop"):  # both: the first solve is cold, re-solves after an edit are warm
        prepared.ipopt(False, max_iterations)  # (for fatrop, IPOPT is the fallback)
        prepared.ipopt(True, max_iterations)
    if solver == "fatrop":
        prepared.fatrop(False, max_iterations)
        prepared.fatrop(True, max_iterations)
    elif solver == "seed-sqp":
        prepared.sqp()
    return prepared


@dataclass
class Solution:
    """A solved (or not) problem: the solver's result and the motion read off it."""

    problem: Problem
    transcribed: Transcribed
    result: SolveResult
    t: np.ndarray  # (S,) sample times (s), a phase boundary repeated where the transcription has it twice
    phase: np.ndarray  # (S,) phase index of each sample
    knot: np.ndarray  # (S,) position of each sample in its phase (knots 0 .. steps; midpoints k + 1/2)
    repeats: np.ndarray  # (S,) True where a sample repeats the previous one's instant (a phase's first node)
    q: np.ndarray  # (S, nq)
    v: np.ndarray  # (S, nv)
    a: np.ndarray  # (S, nv)
    u: np.ndarray  # (S, nu) actuator controls (N m or N)
    force: np.ndarray  # (S, n_contacts, 3) ground force on each contact point (N), world frame
    durations: np.ndarray  # (n_phases,) s
    violated: list[ViolatedConstraint]
    warm_started: bool
    started_from_earlier: bool = False  # primal values of an earlier solution of another structure
    fallback: str | None = None  # why the fast path (fatrop) handed the solve to IPOPT, when it did

    def solver_state(self) -> dict[str, Any]:
        """What the Motion says of the solve: its structure, transcription, and whether it was warm-started
        (or started from an earlier motion's variables, after a constraint was added)."""
        return {"structure": self.transcribed.key, "transcription": self.transcribed.method,
                "warm_started": self.warm_started, "started_from_earlier": self.started_from_earlier} | (
            {"fallback": self.fallback} if self.fallback else {})

    def warm_start(self) -> WarmStart:
        """What a later solve of the same structure starts from."""
        r = self.result
        return WarmStart(structure=self.transcribed.key, transcription=self.transcribed.method,
                         variables=variable_layout(self.transcribed), x=r.x.tolist(),
                         lam_x=r.lam_x.tolist(), lam_g=r.lam_g.tolist())

    def unique(self) -> np.ndarray:
        """Indices of the samples with each time once (at a repeated boundary, the later phase's)."""
        keep = np.ones(self.t.size, dtype=bool)
        keep[:-1] = ~self.repeats[1:]
        return np.flatnonzero(keep)

    def block(self, name: str) -> np.ndarray:
        """The values of constraint block `name` at the solution (empty if the problem has none)."""
        for b in self.transcribed.nlp.blocks:
            if b.name == name:
                return self.result.g[b.start:b.stop]
        return np.zeros(0)


class WindowError(ValueError):
    """A spacetime window that cannot be re-solved (no earlier result of this structure, say)."""


def solve(problem: Problem, *, transcription: TranscriptionName = "hermite_simpson", solver: SolverName = "ipopt",
          guess: Guess | None = None, warm_start: WarmStart | None = None, max_iterations: int = 500,
          layout: SplineLayout | None = None, window: tuple[float, float] | None = None,
          report: ReportFn = no_report, should_stop: StopFn = never_stop) -> Solution:
    """Solve the problem; a warm start of a different structure is ignored (solved cold).

    A window (t0, t1) re-solves only the motion inside it (Cohen 1992): every variable whose reach
    leaves the window keeps the warm start's value (bounds lbx = ubx, which IPOPT takes out of the
    problem), so outside the window the motion is the earlier one and q, v meet it at the window's ends."""
    started = time.perf_counter()
    prepared = prepared_structure(problem, transcription, layout)
    tr = prepared.transcribed
    p = tr.parameter_vector(problem)
    lbx, ubx = variable_bounds(problem, tr)
    warm = warm_start is not None and warm_start.structure == tr.key and len(warm_start.x) == lbx.size
    if solver == "seed-sqp":  # the solver this solve starts with, built (or found built) before it is timed
        prepared.sqp()
    elif solver == "fatrop" and window is None and fatrop_refusal(problem) is None:
        prepared.fatrop(warm, max_iterations)
    else:
        prepared.ipopt(warm, max_iterations, window is not None)
    setup = time.perf_counter() - started
    primal = (not warm and warm_start is not None and window is None and len(warm_start.x) == lbx.size
              and warm_start.variables == variable_layout(tr) != "")
    x0 = np.asarray(warm_start.x, float) if warm or primal else tr.pack(guess or default_guess(problem))
    lbg = ubg = None
    if window is not None:
        lbx, ubx = window_bounds(tr, x0, p, lbx, ubx, window, warm)
        # rows of fixed variables only are constants: unbounded, IPOPT gives each a free slack, where as
        # equalities they would be zero rows of the Jacobian (hundreds of them) and stall it
        fixed_rows = prepared.rows_of_columns()[:, lbx < ubx].getnnz(axis=1) == 0
        lbg, ubg = tr.nlp.lbg.copy(), tr.nlp.ubg.copy()
        lbg[fixed_rows], ubg[fixed_rows] = -np.inf, np.inf
    if solver == "seed-sqp":
        refusal = sqp_refusal(problem)
        if refusal:
            raise SeedSQPError(refusal)
        result = prepared.sqp().solve(x0=x0, p=p, report=report, should_stop=should_stop)
    fallback, fast_s = None, 0.0
    if solver == "fatrop" and (refusal := fatrop_refusal(problem)):
        raise ValueError(refusal)
    if solver == "fatrop" and window is None:
        result = prepared.fatrop(warm, max_iterations).solve(x0=x0, p=p, lbx=lbx, ubx=ubx, report=report,
                                                             should_stop=should_stop)
        fast_s = result.wall_time_s
        if result.status not in ("succeeded", "cancelled"):  # IPOPT solves it, from the same start
            fallback = (f"fatrop ended {result.status} ({result.return_status}) after {result.iterations} "
                        f"iterations in {result.wall_time_s:.3f} s; solved by ipopt")
    if solver == "ipopt" or fallback is not None or (solver == "fatrop" and window is not None):
        ipopt = prepared.ipopt(warm, max_iterations, window is not None)
        x0 = np.clip(x0, lbx, ubx)
        result = ipopt.solve(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, report=report, should_stop=should_stop,
                             lam_x0=np.asarray(warm_start.lam_x, float) if warm else None,
                             lam_g0=np.asarray(warm_start.lam_g, float) if warm else None,
                             sample=iterate_sampler(problem, tr, p))
    if fallback is not None:  # the time spent in both solvers
        result = replace(result, solver="ipopt (fatrop fallback)", return_status=f"{result.return_status}; {fallback}",
                         wall_time_s=result.wall_time_s + fast_s)
    return replace(_solution(problem, tr, replace(result, setup_s=setup), p, lbx, ubx, warm),
                   started_from_earlier=primal, fallback=fallback)


def iterate_sampler(problem: Problem, tr: Transcribed, p: np.ndarray) -> SampleFn:
    """x -> the motion an iterate describes: {"times": [...], "coordinates": {name: [...]}} at the samples the
    Motion will have (each time once), rounded to 1e-6 s and 1e-5 (m or rad); None for a non-finite one."""
    names = problem.model.coordinate_names()
    repeats = np.array([tr.nodes[s].same_time_as_previous for s in tr.samples], dtype=bool)
    keep = np.ones(repeats.size, dtype=bool)
    keep[:-1] = ~repeats[1:]

    def sample(x: np.ndarray) -> dict[str, Any] | None:
        t, q = tr.trajectory(x, p)[:2]
        t, q = np.asarray(t).ravel()[keep], np.asarray(q)[:, keep]
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            return None
        return {"times": np.round(t, 6).tolist(),
                "coordinates": {name: np.round(q[k], 5).tolist() for k, name in enumerate(names)}}

    return sample


def _solution(problem: Problem, tr: Transcribed, result: SolveResult, p: np.ndarray, lbx: np.ndarray,
              ubx: np.ndarray, warm: bool) -> Solution:
    t, q, v, a, u, force = (np.asarray(z) for z in tr.trajectory(result.x, p))
    nc = force.shape[0] // 3
    violated = []
    if result.status != "succeeded":
        nlp = replace(tr.nlp, blocks=tr.timed_blocks(result.x, p))
        violated = violated_constraints(nlp, result.g, result.x, lbx, ubx)
        for item in violated:
            if item.time is not None and not np.isfinite(item.time):
                item.time = None
    stretched = elastic_violations(tr, result.x, p)
    if stretched and result.status == "succeeded":  # the best compromise misses an elastic constraint
        result = replace(result, status="infeasible",
                         return_status=f"{result.return_status}; elastic constraints violated")
    violated = sorted(stretched + violated, key=lambda v: -v.size)[:20]
    nodes = [tr.nodes[s] for s in tr.samples]
    return Solution(problem=problem, transcribed=tr, result=result, t=t.ravel(),
                    phase=np.array([n.phase for n in nodes]), knot=np.array([n.knot for n in nodes]),
                    repeats=np.array([n.same_time_as_previous for n in nodes], dtype=bool),
                    q=q.T, v=v.T, a=a.T, u=u.T, force=force.T.reshape(t.size, nc, 3),
                    durations=np.asarray(tr.durations(result.x, p)).ravel(), violated=violated, warm_started=warm)


def variable_layout(tr: Transcribed) -> str:
    """A key of how x is laid out: the transcription, its spline layout, every block's name and size. Two
    problems alike but for their rows (a pose constraint added) share it, so one's solution is the
    other's first guess."""
    blocks = [(name, where.stop - where.start) for name, where in tr.nlp.variables.items()]
    nodes = [(n.phase, n.pinned, tuple(n.forces)) for n in tr.nodes]
    text = f"{tr.method} {tr.layout.key() if tr.layout is not None else ''} {blocks} {nodes}"
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def window_bounds(tr: Transcribed, x0: np.ndarray, p: np.ndarray, lbx: np.ndarray, ubx: np.ndarray,
                  window: tuple[float, float], warm: bool) -> tuple[np.ndarray, np.ndarray]:
    """The bounds of a window re-solve: variables reaching outside [t0, t1] fixed at the earlier x."""
    if not warm:
        raise WindowError("window: a window re-solves an earlier result of this same problem structure; the "
                          "warm_start job solved another structure (or none is given)")
    if tr.reach is None:
        raise WindowError(f"window: the {tr.method} transcription cannot re-solve a window; use hermite_simpson "
                          "or bspline")
    free = inside_window(tr.reach(x0, p), *window)
    if not free.any():
        raise WindowError(f"window: [{window[0]}, {window[1]}] s holds no variable of this transcription "
                          "(make it longer than a collocation interval)")
    lbx, ubx = lbx.copy(), ubx.copy()
    lbx[~free] = ubx[~free] = x0[~free]
    return lbx, ubx


def elastic_violations(tr: Transcribed, x: np.ndarray, p: np.ndarray, tol: float = 1e-6) -> list[ViolatedConstraint]:
    """The elastic rows whose slack the solution uses: by name, time and size."""
    if not tr.elastic:
        return []
    times = np.asarray(tr.node_times(x, p)).ravel()
    out = []
    for row in tr.elastic:
        size = float(np.sum(x[row.index]))
        if size > tol:
            out.append(ViolatedConstraint(name=f"{row.block} {row.label}", size=size,
                                          time=None if row.node is None else float(times[row.node])))
    return sorted(out, key=lambda v: -v.size)


def sqp_refusal(problem: Problem) -> str | None:
    """Why the seed's SQP (equality constraints, no bounds) cannot take this problem, or None."""
    if any(p.free for p in problem.phases):
        return "seed-sqp needs every phase duration given (a free duration has bounds); use ipopt"
    if any(p.contacts for p in problem.phases):
        return "seed-sqp handles equality constraints only, and contact has inequalities (friction); use ipopt"
    kinds = sorted({c.type for c in problem.constraints} & {"joint_limits", "torque_limits", "ground_clearance",
                                                             "obstacle"})
    if kinds:
        return f"seed-sqp handles equality constraints only, not {', '.join(kinds)}; use ipopt"
    return None

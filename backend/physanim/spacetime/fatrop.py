"""Fatrop (CasADi's `fatrop` nlpsol) on a problem laid out in stages (spacetime/stages.py).

Fatrop is an interior-point method like IPOPT, but it solves each Newton system with a Riccati
recursion over the stages instead of a general sparse factorization, in time linear in the number
of stages. It takes the staged NLP with its layout given (`structure_detection: manual`: nx, nu and
ng per stage) and CasADi's own (expanded SX) derivatives.

What CasADi 3.8's interface does not offer, measured: a dual warm start (lam_g0 and lam_x0 are not
passed on: the first iterate's dual infeasibility is that of a cold start), so a warm start is the
primal point with a small bound push and a small initial barrier. A solve that does not converge
is reported as it ended (iteration_limit or failed); spacetime/solve.py then solves with IPOPT.
"""

from __future__ import annotations

import time
from typing import Any

import casadi as ca
import numpy as np

from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime.ipopt import _IterationCallback
from physanim.spacetime.nlp import NLP, SolveResult, bound_violation
from physanim.spacetime.problem import Problem
from physanim.spacetime.stages import Staged

COLD = {"tol": 1e-8, "mu_init": 1e-1}
WARM = {"tol": 1e-8, "mu_init": 1e-8, "bound_push": 1e-8, "bound_frac": 1e-8}
_FLAGS = {0: "Solve_Succeeded", 1: "Maximum_Iterations_Exceeded"}  # Fatrop's return_flag; others: failures


def fatrop_refusal(problem: Problem) -> str | None:
    """Why the fast path does not take this problem, or None. Measured: on problems with contact (the Luxo
    jump) Fatrop does not converge even from IPOPT's optimum, and from a cold start it may loop inside
    an iteration without returning (no stop flag is read there), so they go to IPOPT at once."""
    if any(p.contacts for p in problem.phases):
        return ("solver fatrop does not take problems with contact phases: measured, it does not converge on "
                "them and can hang inside an iteration; use ipopt")
    return None


class FatropSolver:
    """Fatrop built once for a staged structure (per iteration limit and start: cold or warm)."""

    def __init__(self, staged: Staged, nlp: NLP, *, warm: bool, max_iterations: int = 500):
        self.staged, self.nlp = staged, nlp
        self._callback = _IterationCallback(staged)  # type: ignore[arg-type]  (what it reads, Staged has)
        options = (WARM if warm else COLD) | {"max_iter": max_iterations, "print_level": 0}
        self._solver = ca.nlpsol("fatrop", "fatrop", {"x": staged.x, "p": staged.p, "f": staged.f, "g": staged.g}, {
            "structure_detection": "manual", "N": staged.stages - 1, "nx": staged.nx, "nu": staged.nu,
            "ng": staged.ng, "equality": [bool(lo == hi) for lo, hi in zip(staged.lbg, staged.ubg, strict=True)],
            "expand": True, "print_time": False, "iteration_callback": self._callback, "fatrop": options})
        self._g = ca.Function("g", [nlp.x, nlp.p], [nlp.g])  # the original rows, at the solution

    def solve(self, *, x0: np.ndarray, p: np.ndarray, lbx: np.ndarray, ubx: np.ndarray,
              report: ReportFn = no_report, should_stop: StopFn = never_stop) -> SolveResult:
        s, n, m = self.staged, self.nlp.n_variables, int(self.nlp.g.numel())
        self._callback.report, self._callback.should_stop = report, should_stop
        self._callback.iteration = 0
        lo, hi = s.bounds(lbx, ubx)
        args: dict[str, Any] = {"x0": s.x_of(np.clip(x0, lbx, ubx)), "p": p, "lbx": lo, "ubx": hi,
                                "lbg": s.lbg, "ubg": s.ubg}
        started = time.perf_counter()
        out = self._solver(**args)
        wall = time.perf_counter() - started
        stats = self._solver.stats()
        flag = int(stats.get("fatrop", {}).get("return_flag", -1))
        xs = np.asarray(out["x"]).ravel()
        x = s.original_x(xs, n)
        g = np.asarray(self._g(x, p)).ravel()
        violation = max(float(np.max(bound_violation(g, self.nlp.lbg, self.nlp.ubg), initial=0.0)),
                        float(np.max(bound_violation(x, lbx, ubx), initial=0.0)),
                        float(np.max(np.abs(np.asarray(out["g"]).ravel()[s.row < 0]), initial=0.0)))  # the gaps
        status = "cancelled" if should_stop() else "succeeded" if flag == 0 else \
            "iteration_limit" if flag == 1 else "failed"
        return SolveResult(
            x=x, lam_g=s.original_rows(np.asarray(out["lam_g"]).ravel(), m),
            lam_x=s.original_x(np.asarray(out["lam_x"]).ravel(), n), objective=float(out["f"]), g=g,
            status=status, return_status=_FLAGS.get(flag, f"Fatrop_Return_Flag_{flag}"),
            iterations=int(stats.get("iter_count", self._callback.iteration)), constraint_violation=violation,
            wall_time_s=wall, solver="fatrop")

"""IPOPT through CasADi, with per-iteration progress and a cooperative stop.

CasADi swallows exceptions and signals raised inside callbacks, so stopping works the way IPOPT
allows it: the iteration callback returns nonzero and IPOPT ends with User_Requested_Stop.

Each iteration reports the objective, the primal infeasibility (largest constraint violation) and,
in the message, IPOPT's own dual infeasibility (scaled, as IPOPT prints it). Given a `sample` function
(x -> the motion it describes), the iterations an IterateGate picks also carry the current iterate
(Progress.iterate), for a job to stream while it solves.
"""

import logging
import time
from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from physanim.motion import SolverStatus
from physanim.progress import IterateGate, Progress, ReportFn, StopFn, never_stop, no_report
from physanim.spacetime.nlp import NLP, SolveResult, bound_violation

log = logging.getLogger(__name__)
SampleFn = Callable[[np.ndarray], dict[str, Any] | None]  # primal x -> {"times", "coordinates"}, or None

_STATUS: dict[str, SolverStatus] = {
    "Solve_Succeeded": "succeeded",
    "Solved_To_Acceptable_Level": "succeeded",
    "Feasible_Point_Found": "succeeded",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "iteration_limit",
    "Maximum_CpuTime_Exceeded": "iteration_limit",
    "Maximum_WallTime_Exceeded": "iteration_limit",
    "User_Requested_Stop": "cancelled",
}


class _IterationCallback(ca.Callback):
    """Called by IPOPT after every iteration with the nlpsol outputs (x, f, g, lam_x, lam_g, lam_p)."""

    def __init__(self, nlp: NLP):
        ca.Callback.__init__(self)
        self._nx = nlp.n_variables
        self._ng = int(nlp.g.numel())
        self._np = int(nlp.p.numel())
        self._lbg = nlp.lbg
        self._ubg = nlp.ubg
        self.solver: ca.Function | None = None  # set once built: its stats() carry IPOPT's own figures
        self.report: ReportFn = no_report
        self.should_stop: StopFn = never_stop
        self.sample: SampleFn | None = None
        self.gate = IterateGate()
        self.iteration = 0
        self.construct("ipopt_iteration", {})

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "stop"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        size = {"x": self._nx, "f": 1, "g": self._ng, "lam_x": self._nx, "lam_g": self._ng, "lam_p": self._np}
        return ca.Sparsity.dense(size[ca.nlpsol_out(i)], 1)

    def eval(self, arg: list[Any]) -> list[Any]:
        g = np.asarray(arg[2]).ravel()
        violation = float(np.max(bound_violation(g, self._lbg, self._ubg), initial=0.0))
        dual = float("nan")
        if self.solver is not None:
            dual = self.solver.stats().get("iterations", {}).get("inf_du", [dual])[-1]
        iterate = None
        if self.sample is not None and self.gate.due(self.iteration):
            try:  # an exception raised here would end IPOPT's solve (CasADi cannot pass it through)
                iterate = self.sample(np.asarray(arg[0]).ravel())
            except Exception:
                log.warning("iteration %d: the iterate could not be sampled", self.iteration, exc_info=True)
            iterate = None if iterate is None else {"iteration": self.iteration, **iterate}
        self.report(Progress(iteration=self.iteration, objective=float(arg[1]), constraint_violation=violation,
                             message=f"primal infeasibility {violation:.3e}, dual infeasibility {dual:.3e}",
                             iterate=iterate))
        self.iteration += 1
        return [1 if self.should_stop() else 0]


class IpoptSolver:
    """An IPOPT solver built once for a problem structure; solve() may be called many times.

    `derivatives` may give IPOPT's functions ready-made, for instance compiled per node kind
    (see spacetime/structured.py): {"oracle": {"x", "p", "f", "g"} expressions, "grad_f",
    "jac_g", "hess_lag": casadi Functions with nlpsol's signatures}. By default CasADi derives
    them from the NLP's expressions.
    """

    def __init__(self, nlp: NLP, options: dict[str, Any] | None = None, derivatives: dict[str, Any] | None = None):
        self.nlp = nlp
        self._callback = _IterationCallback(nlp)
        ipopt = {"print_level": 0, "sb": "yes", "tol": 1e-10}
        ipopt.update(options or {})
        derivatives = dict(derivatives or {})
        oracle = derivatives.pop("oracle", {"x": nlp.x, "p": nlp.p, "f": nlp.f, "g": nlp.g})
        self._solver = ca.nlpsol(
            "ipopt",
            "ipopt",
            oracle,
            {"ipopt": ipopt, "print_time": False, "iteration_callback": self._callback, **derivatives},
        )
        self._callback.solver = self._solver

    def solve(
        self,
        *,
        x0: np.ndarray,
        p: np.ndarray,
        lbx: np.ndarray,
        ubx: np.ndarray,
        lam_x0: np.ndarray | None = None,
        lam_g0: np.ndarray | None = None,
        lbg: np.ndarray | None = None,
        ubg: np.ndarray | None = None,
        report: ReportFn = no_report,
        should_stop: StopFn = never_stop,
        sample: SampleFn | None = None,
    ) -> SolveResult:
        """lbg, ubg: other row bounds than the NLP's (a window drops the rows it cannot change); sample: what an
        iterate describes, for the report (nothing is sampled for a report nobody watches)."""
        self._callback.report, self._callback.should_stop = report, should_stop
        self._callback.sample = None if report is no_report else sample
        self._callback.gate = IterateGate()
        self._callback.iteration = 0
        args: dict[str, Any] = {"x0": x0, "p": p, "lbx": lbx, "ubx": ubx,
                                "lbg": self.nlp.lbg if lbg is None else lbg,
                                "ubg": self.nlp.ubg if ubg is None else ubg}
        if lam_x0 is not None:
            args["lam_x0"] = lam_x0
        if lam_g0 is not None:
            args["lam_g0"] = lam_g0
        started = time.perf_counter()
        out = self._solver(**args)
        wall = time.perf_counter() - started
        stats = self._solver.stats()
        x, g = np.asarray(out["x"]).ravel(), np.asarray(out["g"]).ravel()
        violation = max(
            float(np.max(bound_violation(g, self.nlp.lbg, self.nlp.ubg), initial=0.0)),
            float(np.max(bound_violation(x, lbx, ubx), initial=0.0)),
        )
        return_status = str(stats.get("return_status", "unknown"))
        return SolveResult(
            x=x,
            lam_g=np.asarray(out["lam_g"]).ravel(),
            lam_x=np.asarray(out["lam_x"]).ravel(),
            objective=float(out["f"]),
            g=g,
            status=_STATUS.get(return_status, "failed"),
            return_status=return_status,
            iterations=int(stats.get("iter_count", self._callback.iteration)),
            constraint_violation=violation,
            wall_time_s=wall,
            solver="ipopt",
        )

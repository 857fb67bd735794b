"""The seed's SQP iteration, as Witkin & Kass state it, with sparse linear algebra.

Each iteration, from the current variables z:
  minimize cost:      H f^ = -dR/dz                (Newton step on the objective alone)
  apply constraints:  J (f^ + f~) = -c             (linearized constraints met by the total step)
  update solution:    z+ = z + f^ + f~             (the seed's "f+ = f^ + f~" names the step)

J (f^ + f~) = -c has many solutions; we take the f~ that is smallest in the cost's own metric,
min f~' H f~ subject to it, which is one sparse KKT solve. With that choice the iteration is
exactly Newton's method on the KKT conditions, so a quadratic cost with linear constraints (the
particle) converges in one iteration. H may be singular in variables the cost does not depend on
(positions, when R is a sum of squared forces); f^ is zero there.

Only equality constraints and no variable bounds: inequalities need an active-set or interior
method, which is what IPOPT is for.
"""

import time

import casadi as ca
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from physanim.progress import Progress, ReportFn, StopFn, never_stop, no_report
from physanim.spacetime.nlp import NLP, SolveResult


class SeedSQPError(ValueError):
    """The problem is outside what the seed's iteration can solve."""


def _csc(matrix: ca.DM) -> sp.csc_matrix:
    sparsity = matrix.sparsity()
    colind, row = sparsity.get_ccs()
    return sp.csc_matrix((np.asarray(matrix.nonzeros()), row, colind), shape=matrix.shape)


class SeedSQP:
    """The seed's iteration for an equality-constrained problem, built once per structure."""

    def __init__(self, nlp: NLP):
        if not nlp.is_equality_constrained():
            raise SeedSQPError("seed-sqp handles equality constraints only; use ipopt for inequalities")
        self.nlp = nlp
        hessian, gradient = ca.hessian(nlp.f, nlp.x)
        jacobian = ca.jacobian(nlp.g, nlp.x)
        self._eval = ca.Function(
            "seed_sqp_terms", [nlp.x, nlp.p], [nlp.f, gradient, hessian, nlp.g, jacobian],
            ["z", "p"], ["R", "dR", "H", "c", "J"],
        )
        # Variables the cost depends on; the others get no cost step.
        self._cost_vars = np.unique(hessian.sparsity().get_triplet()[1])

    def solve(
        self,
        *,
        x0: np.ndarray,
        p: np.ndarray,
        max_iterations: int = 50,
        tol: float = 1e-9,
        report: ReportFn = no_report,
        should_stop: StopFn = never_stop,
    ) -> SolveResult:
        started = time.perf_counter()
        z = np.array(x0, dtype=float)
        rhs_target = self.nlp.lbg
        n, m = z.size, rhs_target.size
        lam = np.zeros(m)
        status, return_status, iterations = "iteration_limit", "Maximum_Iterations_Exceeded", 0
        for iterations in range(1, max_iterations + 1):
            if should_stop():
                status, return_status, iterations = "cancelled", "User_Requested_Stop", iterations - 1
                break
            _, dR, H, c, J = (ca.DM(v) for v in self._eval(z, p))
            dR, c = np.asarray(dR).ravel(), np.asarray(c).ravel() - rhs_target
            H, J = _csc(H), _csc(J)
            # minimize cost: H f^ = -dR/dz, over the variables the cost depends on.
            f_hat = np.zeros(n)
            idx = self._cost_vars
            if idx.size:
                f_hat[idx] = spla.spsolve(H[idx][:, idx].tocsc(), -dR[idx])
            # apply constraints: J (f^ + f~) = -c, with f~ least in the metric of H. Rows are
            # equilibrated first (dynamics rows scale like m / h^2): same step, far better rounding.
            row = 1.0 / np.maximum(abs(J).max(axis=1).toarray().ravel(), 1e-300)
            Js = sp.diags(row) @ J
            kkt = sp.bmat([[H, Js.T], [Js, None]], format="csc")
            rhs = np.concatenate([np.zeros(n), row * (-c - J @ f_hat)])
            try:
                sol = spla.splu(kkt).solve(rhs)
            except RuntimeError as err:  # singular: constraints dependent or cost flat on them
                raise SeedSQPError(f"the seed's constraint step is singular ({err})") from err
            f_tilde, lam = sol[:n], row * sol[n:]
            z = z + f_hat + f_tilde
            R, dR, _, c, J = (ca.DM(v) for v in self._eval(z, p))
            c, dR, J = np.asarray(c).ravel() - rhs_target, np.asarray(dR).ravel(), _csc(J)
            violation = float(np.max(np.abs(c), initial=0.0))
            dual = J.T @ lam
            stationarity = float(np.max(np.abs(dR + dual), initial=0.0))
            report(Progress(iteration=iterations, objective=float(R), constraint_violation=violation,
                            message=f"stationarity {stationarity:.2e}"))
            # Converged when the KKT conditions hold to `tol` relative to the size of their terms:
            # each constraint against its row of J times the variables, stationarity against the
            # gradient and the constraint forces (rows of the dynamics scale like m / h^2).
            row_scale = np.maximum(np.abs(J).max(axis=1).toarray().ravel(), 1.0) * (1.0 + np.max(np.abs(z)))
            feasible = bool(np.all(np.abs(c) <= tol * row_scale))
            terms = 1.0 + np.abs(dR) + abs(J).T @ np.abs(lam)  # per variable, before cancellation
            stationary = bool(np.all(np.abs(dR + dual) <= tol * terms))
            if feasible and stationary:
                status, return_status = "succeeded", "Converged"
                break
        R, _, _, c, _ = (ca.DM(v) for v in self._eval(z, p))
        g = np.asarray(c).ravel()
        return SolveResult(
            x=z, lam_g=lam, lam_x=np.zeros(n), objective=float(R), g=g,
            status=status, return_status=return_status, iterations=iterations,
            constraint_violation=float(np.max(np.abs(g - rhs_target), initial=0.0)),
            wall_time_s=time.perf_counter() - started, solver="seed-sqp",
        )

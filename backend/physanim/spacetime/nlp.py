"""A transcribed problem: decision variables, parameters, objective and named constraint blocks.

Transcriptions produce an `NLP`; solvers (IPOPT, the seed's SQP) consume it. Names of variable
views and constraint blocks travel with it, so a failed solve can say which constraint is
violated, at which time, by how much.
"""

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from physanim.motion import SolverStatus, ViolatedConstraint


@dataclass(frozen=True)
class ConstraintBlock:
    """Rows [start, stop) of g, all of one kind; `times` gives each row's time when it has one, and
    `labels` what each row is about (a degree of freedom, a contact point), when the block says."""

    name: str
    start: int
    stop: int
    times: np.ndarray | None = None
    labels: tuple[str, ...] | None = None


@dataclass
class NLP:
    """min f(x, p) s.t. lbg <= g(x, p) <= ubg, lbx <= x <= ubx."""

    x: ca.SX
    p: ca.SX
    f: ca.SX
    g: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray
    blocks: list[ConstraintBlock]
    variables: dict[str, slice] = field(default_factory=dict)

    @property
    def n_variables(self) -> int:
        return int(self.x.numel())

    def is_equality_constrained(self) -> bool:
        return bool(np.all(self.lbg == self.ubg))


@dataclass
class SolveResult:
    """A solver's answer, readable whether or not it succeeded (the last iterate is kept)."""

    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    objective: float
    g: np.ndarray
    status: SolverStatus
    return_status: str
    iterations: int
    constraint_violation: float
    wall_time_s: float
    solver: str
    setup_s: float = 0.0  # building the solver, when the caller measured it


def bound_violation(values: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """How far each value lies outside [lower, upper] (0 inside)."""
    return np.maximum(np.maximum(lower - values, values - upper), 0.0)


def violated_constraints(
    nlp: NLP,
    g: np.ndarray,
    x: np.ndarray,
    lbx: np.ndarray,
    ubx: np.ndarray,
    *,
    tol: float = 1e-6,
    limit: int = 20,
) -> list[ViolatedConstraint]:
    """The worst violations of the iterate, each named by block and time, largest first."""
    found: list[ViolatedConstraint] = []
    gv = bound_violation(g, nlp.lbg, nlp.ubg)
    for block in nlp.blocks:
        for row in range(block.start, block.stop):
            if gv[row] > tol:
                t = None if block.times is None else float(block.times[row - block.start])
                name = block.name if block.labels is None else f"{block.name} {block.labels[row - block.start]}"
                found.append(ViolatedConstraint(name=name, time=t, size=float(gv[row])))
    xv = bound_violation(x, lbx, ubx)
    for name, view in nlp.variables.items():
        for k, size in enumerate(xv[view]):
            if size > tol:
                found.append(ViolatedConstraint(name=f"{name}[{k}] bounds", time=None, size=float(size)))
    found.sort(key=lambda v: -v.size)
    return found[:limit]

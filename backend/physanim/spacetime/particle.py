"""The seed's spacetime example: one particle in one dimension goes from A to B in a given time,
as lazily as possible.

Transcription as the seed writes it: samples x_1..x_n at spacing h = T / (n - 1), forces f_1..f_n,
  c_a = x_1 - a,  c_b = x_n - b,  c_i = m (x_{i+1} - 2 x_i + x_{i-1}) / h^2 - f_i - m g,
  R = sum f_i^2.
The accelerations at the first and last samples need x_0 and x_{n+1}; these two ghost samples
are variables. `rest_at_ends` fixes them with the seed's velocity (x_i - x_{i-1}) / h = 0 at both
ends (the particle is at rest before and after the interval); otherwise they are free and the
optimum is the ballistic motion, f = 0.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from physanim import cache
from physanim.limits import DurationLimit, StepsLimit
from physanim.motion import ViolatedConstraint
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime.ipopt import IpoptSolver
from physanim.spacetime.nlp import NLP, ConstraintBlock, SolveResult, violated_constraints
from physanim.spacetime.sqp import SeedSQP


class ParticleProblem(BaseModel):
    """A 1D particle from `start` to `end` in `duration`, minimizing the sum of squared forces."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    mass: float = Field(default=1.0, gt=0, le=1e6, description="particle mass (kg)")
    start: float = Field(default=0.0, ge=-1e4, le=1e4, description="position A at t = 0 (m)")
    end: float = Field(default=1.0, ge=-1e4, le=1e4, description="position B at t = duration (m)")
    duration: DurationLimit = Field(default=1.0, gt=0, description="time to go from A to B (s)")
    steps: StepsLimit = Field(default=100, ge=3, description="number of time samples n")
    rest_at_ends: bool = Field(default=True, description="zero velocity at both ends")
    gravity: float = Field(default=0.0, ge=-1e3, le=1e3, description="acceleration of gravity along the axis (m/s^2)")
    solver: Literal["ipopt", "seed-sqp"] = Field(default="ipopt", description="optimizer")
    max_force: float | None = Field(default=None, gt=0, description="bound on |f_i| (N); ipopt only")

    @field_validator("max_force")
    @classmethod
    def _sqp_has_no_bounds(cls, value: float | None, info: ValidationInfo) -> float | None:
        if value is not None and info.data.get("solver") == "seed-sqp":
            raise ValueError("needs solver 'ipopt': the seed's SQP handles equality constraints only")
        return value


@cache.cached("spacetime.particle_nlps", size=8)
def transcribe(steps: int, rest_at_ends: bool) -> NLP:
    """The seed's finite-difference transcription; parameters p = [m, a, b, h, g]."""
    n = steps
    m, a, b, h, g = (ca.SX.sym(name) for name in ("m", "a", "b", "h", "g"))
    x = ca.SX.sym("x", n + 2)  # x_0 .. x_{n+1}; x_0 and x_{n+1} are the ghost samples
    f = ca.SX.sym("f", n)
    acceleration = (x[2:] - 2 * x[1:-1] + x[:-2]) / h**2
    rows = [("start", x[1] - a, None), ("end", x[n] - b, None), ("dynamics", m * acceleration - f - m * g, "all")]
    if rest_at_ends:
        rows += [("rest_start", (x[1] - x[0]) / h, None), ("rest_end", (x[n + 1] - x[n]) / h, None)]
    blocks, exprs, row = [], [], 0
    for name, expr, timed in rows:
        size = int(expr.numel())
        blocks.append(ConstraintBlock(name, row, row + size, np.arange(n, dtype=float) if timed else None))
        exprs.append(expr)
        row += size
    zeros = np.zeros(row)
    return NLP(
        x=ca.vertcat(x, f), p=ca.vertcat(m, a, b, h, g), f=ca.sumsqr(f), g=ca.vertcat(*exprs),
        lbg=zeros, ubg=zeros, blocks=blocks, variables={"x": slice(0, n + 2), "f": slice(n + 2, 2 * n + 2)},
    )


@cache.cached("spacetime.particle_ipopt", size=8)
def ipopt_solver(steps: int, rest_at_ends: bool) -> IpoptSolver:
    # The problem is a QP: IPOPT need not re-evaluate constant derivatives.
    return IpoptSolver(transcribe(steps, rest_at_ends),
                       {"hessian_constant": "yes", "jac_c_constant": "yes", "jac_d_constant": "yes"})


@cache.cached("spacetime.particle_sqp", size=8)
def seed_sqp_solver(steps: int, rest_at_ends: bool) -> SeedSQP:
    return SeedSQP(transcribe(steps, rest_at_ends))


def solve_particle(
    spec: ParticleProblem, *, report: ReportFn = no_report, should_stop: StopFn = never_stop
) -> tuple[SolveResult, NLP, np.ndarray]:
    """Solve the transcribed problem; returns the solver's result, the NLP and the sample times."""
    n = spec.steps
    h = spec.duration / (n - 1)
    nlp = transcribe(n, spec.rest_at_ends)
    p = np.array([spec.mass, spec.start, spec.end, h, spec.gravity])
    x0 = np.zeros(nlp.n_variables)
    x0[nlp.variables["x"]] = np.linspace(spec.start, spec.end, n + 2)  # straight line, ghosts included
    started = time.perf_counter()
    solver = (seed_sqp_solver if spec.solver == "seed-sqp" else ipopt_solver)(n, spec.rest_at_ends)
    setup = time.perf_counter() - started
    if spec.solver == "seed-sqp":
        result = solver.solve(x0=x0, p=p, report=report, should_stop=should_stop)
    else:
        lbx, ubx = bounds(nlp, spec)
        result = solver.solve(x0=x0, p=p, lbx=lbx, ubx=ubx, report=report, should_stop=should_stop)
    result.setup_s = setup
    return result, nlp, np.arange(n) * h


def bounds(nlp: NLP, spec: ParticleProblem) -> tuple[np.ndarray, np.ndarray]:
    lbx, ubx = np.full(nlp.n_variables, -np.inf), np.full(nlp.n_variables, np.inf)
    if spec.max_force is not None:
        lbx[nlp.variables["f"]], ubx[nlp.variables["f"]] = -spec.max_force, spec.max_force
    return lbx, ubx


def resimulate_end_error(spec: ParticleProblem, x: np.ndarray, f: np.ndarray, refine: int = 10) -> float:
    """Integrate m x'' = f + m g with the optimized forces (linearly interpolated) on a `refine`
    times finer step, from the optimized start; return |x(T) - end| in metres."""
    n = spec.steps
    h = spec.duration / (n - 1)
    xs = x[1:-1]
    velocity = (x[2] - x[0]) / (2 * h)  # the central difference the transcription implies at t = 0
    fine = np.linspace(0.0, spec.duration, (n - 1) * refine + 1)
    accel = np.interp(fine, np.arange(n) * h, f) / spec.mass + spec.gravity
    dt = fine[1] - fine[0]
    # Velocity Verlet with the known acceleration samples, summed in closed form (the acceleration does not
    # depend on the state): v_k = v_0 + dt sum_{i<k} (a_i + a_{i+1}) / 2, x_N = x_0 + sum_{k<N} (v_k dt + a_k dt^2 / 2).
    # A Python loop over the (steps - 1) * refine fine steps cost more than the solve at 100 000 steps (issue 19).
    steps = np.concatenate([[0.0], np.cumsum(0.5 * (accel[:-1] + accel[1:]) * dt)])[:-1]
    position = xs[0] + np.sum((velocity + steps) * dt + 0.5 * accel[:-1] * dt**2)
    return abs(float(position) - spec.end)


PREPARE_MAX_STEPS = 20_000  # beyond, a build takes seconds: the job builds its own, the cache stays lean


def prepare(spec: ParticleProblem) -> None:
    """Build the solver for this structure (steps, rest_at_ends) in this process (small ones only)."""
    if spec.steps <= PREPARE_MAX_STEPS:
        (seed_sqp_solver if spec.solver == "seed-sqp" else ipopt_solver)(spec.steps, spec.rest_at_ends)


@dataclass
class ParticleSolution:
    result: SolveResult
    times: np.ndarray  # (n,) s
    x: np.ndarray  # (n,) positions (m), the ghost samples left out
    f: np.ndarray  # (n,) forces (N)
    violated: list[ViolatedConstraint]  # empty when the solver succeeded
    validity: dict[str, float]


def solve(spec: ParticleProblem, *, report: ReportFn = no_report, should_stop: StopFn = never_stop
          ) -> ParticleSolution:
    """The solved problem read off: samples, forces, what is violated (dynamics rows dated), validity figures."""
    result, nlp, times = solve_particle(spec, report=report, should_stop=should_stop)
    x_all, f = result.x[nlp.variables["x"]], result.x[nlp.variables["f"]]
    dynamics = next(b for b in nlp.blocks if b.name == "dynamics")
    lbx, ubx = bounds(nlp, spec)
    violated = [] if result.status == "succeeded" else violated_constraints(nlp, result.g, result.x, lbx, ubx)
    for v in violated:  # rows of the dynamics block are sample indices; give them their time
        if v.name == "dynamics" and v.time is not None:
            v.time = float(times[int(v.time)])
    validity = {"dynamics_residual_N": float(np.max(np.abs(result.g[dynamics.start:dynamics.stop]))),
                "resimulated_end_error_m": resimulate_end_error(spec, x_all, f)}
    return ParticleSolution(result, times, x_all[1:-1], f, violated, validity)

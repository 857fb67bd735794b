"""The seed's spacetime example: one particle in one dimension goes from A to B in a given time, as
lazily as possible (the problem, its transcription and solvers: spacetime/particle.py)."""

from __future__ import annotations

from typing import Any, Literal

from physanim.models.geometry import BodyDisplay, DisplayModel, Geometry
from physanim.motion import BodyTrack, Handle, Motion, SolverReport
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime import particle
from physanim.tasks.base import Solved, SpecBase, TaskKind

RADIUS = 0.05  # m; fixed, so dragging a marker does not resize the particle
INTERACTIVE_STEPS = 5000  # a cold solve of 5000 steps takes about a second (2000: 0.4 s), solver build included


class ParticleSpec(particle.ParticleProblem, SpecBase):
    """A 1D particle from `start` to `end` in `duration`, minimizing the sum of squared forces."""

    kind: Literal["particle"]


def prepare(spec: ParticleSpec) -> None:
    particle.prepare(spec)


def solve(spec: ParticleSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    """Spec in, Motion out. (A QP solved in one iteration needs no warm start.)"""
    solution = particle.solve(spec, report=report, should_stop=should_stop)
    r = solution.result
    return Solved(Motion(
        kind="particle",
        times=solution.times.tolist(),
        coordinates={"x": solution.x.tolist()},
        forces={"f": solution.f.tolist()},
        bodies={"particle": BodyTrack(position=[[float(xi), RADIUS, 0.0] for xi in solution.x],
                                      quaternion=[[1.0, 0.0, 0.0, 0.0]] * len(solution.x))},
        model=DisplayModel(name="particle", bodies=[BodyDisplay(name="particle", geometry=[
            Geometry(type="sphere", size=[RADIUS], color="#f0a040")])]),
        solver=SolverReport(name=r.solver, status=r.status, return_status=r.return_status, iterations=r.iterations,
                            objective=r.objective, constraint_violation=r.constraint_violation,
                            wall_time_s=r.wall_time_s, setup_s=r.setup_s),
        validity=solution.validity,
        handles=[Handle(name="start", label="A", position=[spec.start, RADIUS, 0.0], bind={"x": "start"}),
                 Handle(name="end", label="B", position=[spec.end, RADIUS, 0.0], bind={"x": "end"})],
        violated_constraints=solution.violated,
    ))


def interactive(spec: ParticleSpec) -> bool:
    return spec.steps <= INTERACTIVE_STEPS


KIND = TaskKind("particle", ParticleSpec, solve, prepare=prepare, interactive=interactive)

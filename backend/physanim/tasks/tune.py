"""The `tune` task: a controller's parameters optimized for a task objective over simulated rollouts.

The creature's gait (an oscillator driving a joint servo, control/creatures.py) is rolled out
for `duration` seconds per candidate; CMA-ES (control/tuning.py) minimizes the weighted
objective terms over the parameters named in `tune`, generation after generation, with the
rollouts spread over a pool of processes. With `skill`, it learns a skill table instead
(move_forward at each grid velocity, and turn if a turn rate is given), for `locomotion`. With
`task`, it tunes the named numbers of another task's controller, a control graph's or a tracking
scene's (control/tunable.py), for an objective in the same vocabulary (control/objectives.py).

The result: the best controller's motion, and in solver_state the tuned controller as a
reusable spec (`controller`), the skill table (`skills`) and the search (`search`). A later tune
job of the same structure starts from the tuned controller (`warm_start`: this job's id).
"""

from __future__ import annotations

import time
from typing import Literal

from pydantic import BaseModel, Field, ValidationInfo, field_validator, model_validator

from physanim.control.creatures import CREATURES, Fluid, OscillatorSpec, TunedParameter, cached_gait_loop
from physanim.control.objectives import ObjectiveTerm, check_symbolic, check_terms
from physanim.control.pool import available_cores
from physanim.control.recording import gait_motion
from physanim.control.skills import SkillGrid, forward_terms, learn_skills, tune_gait
from physanim.control.tunable import TaskTuning, tune_task
from physanim.control.tuning import CMASettings
from physanim.limits import DurationLimit, dt_within_step_limit
from physanim.motion import SolverReport
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks.base import Solved, SpecBase, TaskKind


class TuneSpec(SpecBase):
    """Tune a controller by CMA-ES over rollouts: a creature's gait, or the named numbers of a control graph or a
    tracking scene (`task`)."""

    kind: Literal["tune"]
    creature: Literal["swimmer"] = Field(default="swimmer", description="a creature of control/creatures.py")
    controller: OscillatorSpec = Field(default_factory=OscillatorSpec, description="the gait to start from")
    tune: list[TunedParameter] = Field(
        default_factory=lambda: [TunedParameter(name=n) for n in ("amplitude", "frequency", "phase")], min_length=1)
    objective: list[ObjectiveTerm] = Field(
        default_factory=lambda: [ObjectiveTerm(type="distance", after=1.0), ObjectiveTerm(type="effort", weight=1e-2)],
        min_length=1, max_length=16, description="weighted terms, summed and minimized")
    skill: SkillGrid | None = Field(default=None, description="learn a skill table instead of one objective "
                                                               "(by CMA-ES)")
    task: TaskTuning | None = Field(default=None, description="tune the numbers of another task's controller "
                                    "instead of the creature's gait: a control_graph or a tracking spec (CMA-ES; "
                                    "`cma` and `processes` apply, the gait fields not)")
    graph: TaskTuning | None = Field(default=None, description="a control graph to tune: the same as `task` with a "
                                     "control_graph spec (kept for specs written before `task`)")
    fluid: Fluid = Field(default_factory=Fluid)
    duration: DurationLimit = Field(default=5.0, gt=0.0, le=120.0, description="simulated time per rollout (s)")
    dt: float = Field(default=1e-3, ge=1e-4, le=1e-2, description="simulation step (s)")
    integrator: Literal["rk4", "euler"] = "rk4"
    method: Literal["cma", "shooting"] = Field(default="cma", description="cma: CMA-ES over compiled rollouts in a "
                                               "pool; shooting: IPOPT with gradients through the rollout (local)")
    cma: CMASettings = Field(default_factory=CMASettings)
    iterations: int = Field(default=20, ge=1, le=500, description="shooting: IPOPT's iteration limit")
    processes: int | None = Field(default=None, ge=1, le=64, description="rollout processes; default: the cores")
    warm_start: str | None = Field(default=None, max_length=64, description="id of an earlier tune job to start from")

    @field_validator("tune")
    @classmethod
    def _unique(cls, tune: list[TunedParameter]) -> list[TunedParameter]:
        names = [t.name for t in tune]
        if len(set(names)) != len(names):
            raise ValueError(f"each parameter may be tuned once; got {names}")
        return tune

    @field_validator("controller")
    @classmethod
    def _sizes(cls, controller: OscillatorSpec, info: ValidationInfo) -> OscillatorSpec:
        joints = len(CREATURES[info.data.get("creature", "swimmer")].joints)
        for name in ("amplitude", "phase", "offset"):
            value = getattr(controller, name)
            if isinstance(value, list) and len(value) != joints:
                raise ValueError(f"{name} needs one value per joint ({joints}) or a single number; got {len(value)}")
        return controller

    @field_validator("objective")
    @classmethod
    def _terms(cls, terms: list[ObjectiveTerm], info: ValidationInfo) -> list[ObjectiveTerm]:
        creature = info.data.get("creature", "swimmer")
        check_terms(terms, CREATURES[creature].load().coordinate_names(), ["torque", "com", "heading"],
                    f"the {creature}")
        return terms

    _steps_within_limit = field_validator("dt")(dt_within_step_limit)

    @model_validator(mode="after")
    def _one_target(self) -> TuneSpec:
        if self.graph is not None and self.task is not None:
            raise ValueError("give `task` (or `graph`, its older name for a control graph), not both")
        if self.graph is not None and self.graph.kind != "control_graph":
            raise ValueError(f"graph.spec.kind: `graph` tunes a control graph; put a {self.graph.kind} spec in `task`")
        if self.tuned_task is not None and (self.skill is not None or self.method != "cma"):
            raise ValueError("a task's numbers are tuned by CMA-ES alone: give `task` without `skill` or `method`")
        if self.method == "shooting":
            check_symbolic(self.objective)
        return self

    @property
    def tuned_task(self) -> TaskTuning | None:
        return self.task or self.graph


class TuneWarmStart(BaseModel):
    """What a tune job leaves for the next one of the same structure: its tuned gait."""

    key: str = Field(description="the structure it was tuned for (creature, step, integrator, tuned names)")
    controller: OscillatorSpec


def structure_key(spec: TuneSpec) -> str:
    return f"tune:{spec.creature}:{spec.dt:g}:{spec.integrator}:{','.join(t.name for t in spec.tune)}"


def prepare(spec: TuneSpec) -> None:
    """Build and compile the creature's closed loop (or the graph's step) in this process."""
    if spec.tuned_task is not None:
        spec.tuned_task.tunable().numbers()  # declared and built (a scene or a graph's step)
    else:
        cached_gait_loop(spec.creature, spec.dt, spec.integrator)


def solve(spec: TuneSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: TuneWarmStart | None = None) -> Solved:
    if spec.tuned_task is not None:
        return _solve_task(spec, spec.tuned_task, report=report, should_stop=should_stop)
    started = time.perf_counter()
    gait = cached_gait_loop(spec.creature, spec.dt, spec.integrator)
    processes = spec.processes or available_cores()
    start = warm_start.controller if warm_start is not None and warm_start.key == structure_key(spec) \
        else spec.controller
    solver_state: dict = {}
    if spec.skill is not None:
        table, results = learn_skills(gait, velocities=spec.skill.velocities, turn_rate=spec.skill.turn_rate,
                                      fluid=spec.fluid, start=start, duration=spec.duration,
                                      generations=spec.cma.generations, population=spec.cma.population,
                                      seed=spec.cma.seed, processes=processes, report=report, should_stop=should_stop)
        velocity = table.move_forward[-1].velocity
        best, terms = table.forward(velocity), forward_terms(velocity)
        solver_state["skills"] = table.model_dump()
        status = "cancelled" if any(r.status == "cancelled" for r in results) else "succeeded"
        reason = f"{len(results)} gaits tuned"
        generations = sum(r.generations for r in results)
        objective, initial = results[-1].objective, results[-1].initial_objective
    else:
        bounds = {f"gait.{t.name}": (t.lower, t.upper) for t in spec.tune if t.lower is not None or t.upper is not None}
        limits = {n: (lo if lo is not None else gait.creature.bounds[n][0], hi if hi is not None
                      else gait.creature.bounds[n][1]) for n, (lo, hi) in bounds.items()}
        shooting = spec.method == "shooting"
        result, best, _ = tune_gait(gait, start=start, fluid=spec.fluid, tuned=[f"gait.{t.name}" for t in spec.tune],
                                    terms=spec.objective, duration=spec.duration,
                                    generations=spec.iterations if shooting else spec.cma.generations,
                                    population=spec.cma.population, sigma=spec.cma.sigma, seed=spec.cma.seed,
                                    processes=processes, bounds=limits, method=spec.method, report=report,
                                    should_stop=should_stop)
        terms, status, reason = spec.objective, result.status, result.return_status
        generations, objective, initial = result.generations, result.objective, result.initial_objective
        solver_state["search"] = {"method": spec.method, "history": result.history, "evaluations": result.evaluations,
                                  "sigma": result.sigma}
    solver_state["controller"] = best.model_dump()
    solver = SolverReport(name="ipopt-shooting" if spec.method == "shooting" and spec.skill is None else "cma-es",
                          status=status, return_status=reason, iterations=generations, objective=objective,
                          wall_time_s=time.perf_counter() - started)
    motion = gait_motion(gait, best, fluid=spec.fluid, duration=spec.duration, terms=terms, solver=solver,
                         initial=initial, solver_state=solver_state)
    return Solved(motion, TuneWarmStart(key=structure_key(spec), controller=best))


def _solve_task(spec: TuneSpec, tuning: TaskTuning, *, report: ReportFn, should_stop: StopFn) -> Solved:
    """The best candidate's motion (run once more with the tuned numbers); in solver_state the tuned numbers and
    the task's spec with them in place (under its kind's name), to run again."""
    started = time.perf_counter()
    search = tune_task(tuning, generations=spec.cma.generations, population=spec.cma.population,
                       sigma=spec.cma.sigma, seed=spec.cma.seed, processes=spec.processes or available_cores(),
                       report=report, should_stop=should_stop)
    result = search.result
    solver = SolverReport(name="cma-es", status=result.status, return_status=result.return_status,
                          iterations=result.generations, objective=result.objective,
                          wall_time_s=time.perf_counter() - started)
    motion = tuning.tunable().motion(search.tuned, solver)
    motion.validity = {**motion.validity, "objective": result.objective, "initial_objective": result.initial_objective,
                       "evaluations": float(result.evaluations)}
    motion.solver_state = {**(motion.solver_state or {}), "tuned": search.tuned, tuning.kind: search.spec,
                           "search": {"method": "cma", "history": result.history, "evaluations": result.evaluations,
                                      "sigma": result.sigma}}
    return Solved(motion)


KIND = TaskKind("tune", TuneSpec, solve, prepare=prepare, warm_start=TuneWarmStart)

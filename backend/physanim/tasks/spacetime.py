"""The general spacetime problem (Witkin & Kass): a model, a contact schedule, named constraints
over the whole interval, a weighted objective; solved as one constrained minimization.

The spec is the declared problem (spacetime/problem.py) plus how to solve it: the transcription,
the solver, an iteration limit, an optional initial guess and an optional warm start. See
docs/spacetime.md for every constraint and objective.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, PrivateAttr, ValidationError, ValidationInfo, field_validator, model_validator

from physanim.dynamics import Figure
from physanim.models.checks import FieldErrors
from physanim.models.fields import inline_if_stored
from physanim.models.library import UnknownModelError, load_model
from physanim.models.schema import Model
from physanim.motion import Ghost, Handle, Motion
from physanim.motion.build import figure_ghost
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.settings import get_settings
from physanim.spacetime import solve as engine
from physanim.spacetime.constraints import AXES, Constraint
from physanim.spacetime.fatrop import fatrop_refusal
from physanim.spacetime.motion import solution_motion
from physanim.spacetime.problem import Objective, Phase, Problem
from physanim.spacetime.refine import solve_refined
from physanim.spacetime.solve import WarmStart
from physanim.spacetime.transcription import Guess, SplineLayout, TranscriptionName, default_layout, structure_key
from physanim.spacetime.transcription.bspline import BALL_AND_FREE
from physanim.spacetime.validity import prepare_resimulation, resimulate
from physanim.tasks.base import Lookup, Solved, SpecBase, SpecReferenceError, TaskKind, with_examples


class GuessSpec(SpecBase):
    """An initial guess: coordinates at increasing times (others start at 0)."""

    times: list[float] = Field(min_length=2, max_length=10_000, description="s, strictly increasing")
    q: dict[str, list[float]] = Field(description="coordinate name -> value at each time (rad or m)")

    @model_validator(mode="after")
    def _shapes(self) -> GuessSpec:
        if np.any(np.diff(self.times) <= 0):
            raise ValueError("guess.times must increase strictly")
        for name, values in self.q.items():
            if len(values) != len(self.times):
                raise ValueError(f"guess.q.{name} has {len(values)} values for {len(self.times)} times")
        return self


class WindowSpec(SpecBase):
    """A spacetime window (Cohen 1992): re-solve only the motion between t0 and t1 of the `warm_start` job."""

    t0: float = Field(ge=0.0, le=1e4, description="s, the window's start")
    t1: float = Field(ge=0.0, le=1e4, description="s, the window's end (after t0)")

    @model_validator(mode="after")
    def _ordered(self) -> WindowSpec:
        if self.t1 <= self.t0:
            raise ValueError(f"t1 ({self.t1} s) must come after t0 ({self.t0} s)")
        return self


class RefineSpec(SpecBase):
    """Hierarchical refinement (Liu, Gortler & Cohen 1994): solve on few control points, then split the spans
    where the motion between collocation nodes still breaks the equations of motion, and solve again."""

    levels: int = Field(default=3, ge=1, le=6, description="solves, the first on the coarse space")
    tolerance: float = Field(default=1.0, gt=0.0, le=1e6, description="N m (or N): a span is split when the "
                             "equations of motion miss by more than this between its nodes")


class SpacetimeSpec(SpecBase):
    """A spacetime-constraints problem and how to solve it."""

    model_config = with_examples({
        "kind": "spacetime", "model": "pendulum", "phases": [{"name": "swing", "steps": 60, "duration": 2.0}],
        "constraints": [{"type": "pose", "name": "hanging", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                        {"type": "pose", "name": "up", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0.0}}],
        "objectives": [{"type": "torque_squared"}]})

    kind: Literal["spacetime"]
    model: str | Model = Field(description="a built-in model's name, or a model given inline")
    phases: list[Phase] = Field(min_length=1, max_length=32, description="the contact schedule, in order")
    constraints: list[Constraint] = Field(default_factory=list, max_length=200)
    objectives: list[Objective] = Field(default_factory=lambda: [Objective(type="torque_squared")], max_length=16)
    friction: float | None = Field(default=None, ge=0.0, le=10.0, description="Coulomb coefficient of contacts")
    mass_scales: dict[str, Annotated[float, Field(gt=0.0, le=100.0)]] = Field(
        default_factory=dict, max_length=64, description="body -> factor on its mass and inertia, a value of the "
        "problem: a job with other factors re-solves the same structure, warm from `warm_start`")
    transcription: TranscriptionName = Field(default="hermite_simpson")
    control_points: int | list[int] | None = Field(
        default=None, description="bspline: control points per coordinate, for every phase or one count per "
                                  "phase (at least 4; default a span per collocation interval, steps + 3)")
    refine: RefineSpec | None = Field(default=None, description="bspline: hierarchical refinement, starting "
                                      "from `control_points` (default a span per four collocation intervals)")
    window: WindowSpec | None = Field(default=None, description="re-solve only this window of the warm_start job")
    solver: Literal["ipopt", "seed-sqp", "fatrop"] = Field(
        default="ipopt", description="ipopt (MUMPS); seed-sqp (equality constraints only); fatrop: the problem laid "
        "out in stages and solved by a Riccati-based interior point, IPOPT solving it when fatrop fails (the result "
        "says so); hermite_simpson and finite_differences, no contact phases")
    max_iterations: int = Field(default=500, ge=1, le=5000)
    guess: GuessSpec | None = None
    warm_start: str | None = Field(default=None, max_length=64, description="id of an earlier job of this structure")
    _problem: Problem | None = PrivateAttr(default=None)

    @field_validator("model")
    @classmethod
    def _known_model(cls, value: str | Model) -> str | Model:
        value = inline_if_stored(value)  # an imported model goes into the job whole
        if isinstance(value, str):
            try:
                load_model(value)
            except UnknownModelError as err:
                raise ValueError(str(err)) from err
        return value

    @field_validator("mass_scales")
    @classmethod
    def _known_bodies(cls, value: dict[str, float], info: ValidationInfo) -> dict[str, float]:
        """Unknown bodies are an error at this field (the problem's own check would name no field)."""
        model = info.data.get("model")
        if model is not None and value:
            bodies = [b.name for b in (load_model(model) if isinstance(model, str) else model).bodies]
            unknown = sorted(set(value) - set(bodies))
            if unknown:
                raise ValueError(f"no body named {unknown}; known: {bodies}")
        return value

    @model_validator(mode="after")
    def _a_problem(self) -> SpacetimeSpec:
        settings = get_settings()
        steps = sum(p.steps for p in self.phases)
        if steps > settings.max_steps:
            raise ValueError(f"at most {settings.max_steps} steps are allowed on this server, got {steps}")
        longest = sum(p.bounds()[1] for p in self.phases)
        if longest > settings.max_duration_s:
            raise ValueError(f"at most {settings.max_duration_s} s of motion are allowed on this server, "
                             f"the phases may last {longest} s")
        try:
            problem = self.problem()  # names checked here, each error saying which constraint
        except ValidationError as err:
            raise ValueError("; ".join(e["msg"].removeprefix("Value error, ") for e in err.errors())) from err
        if self.solver == "seed-sqp" and (why := engine.sqp_refusal(problem)):
            raise ValueError(why)
        if self.solver == "fatrop" and (why := fatrop_refusal(problem)):
            raise ValueError(why)
        if self.solver == "fatrop" and self.transcription == "bspline":
            raise ValueError("solver fatrop needs the variables laid out by node (stages): a control point acts on "
                             "several nodes, so the bspline transcription cannot be staged; use ipopt, or "
                             "hermite_simpson or finite_differences with fatrop")
        errors = FieldErrors()
        if self.transcription == "bspline" and problem.model.quaternion_starts():
            errors.add(("transcription",), self.transcription, "value_error", BALL_AND_FREE)
        self._check_control_points(errors)
        if self.window is not None:
            if self.warm_start is None:
                errors.add(("window",), None, "value_error", "a window re-solves part of an earlier result: give "
                                                             "its job id as warm_start")
            if self.transcription == "finite_differences" or self.solver != "ipopt":
                errors.add(("window",), None, "value_error", "windows are re-solved by ipopt with the "
                                                             "hermite_simpson or bspline transcription")
            if self.refine is not None:
                errors.add(("window",), None, "value_error", "a window re-solve keeps the earlier result's "
                                                             "control points; drop refine")
        errors.raise_if_any("SpacetimeSpec")
        return self

    def _check_control_points(self, errors: FieldErrors) -> None:
        if self.transcription != "bspline":
            for name in ("control_points", "refine"):
                if getattr(self, name) is not None:
                    errors.add((name,), None, "value_error", "only the bspline transcription has control points")
            return
        counts = self.control_points_per_phase()
        if counts is None:
            return
        if len(counts) != len(self.phases):
            errors.add(("control_points",), counts, "value_error", f"{len(counts)} counts for {len(self.phases)} "
                                                                   "phases")
            return
        for k, (count, phase) in enumerate(zip(counts, self.phases, strict=True)):
            if not 4 <= count <= phase.steps + 3:
                errors.add(("control_points",), count, "value_error",
                           f"phase {k} ({phase.name}) may have 4 to steps + 3 = {phase.steps + 3} control points "
                           f"(a span per collocation interval at most), got {count}")

    def control_points_per_phase(self) -> list[int] | None:
        if self.control_points is None:
            return None
        if isinstance(self.control_points, int):
            return [self.control_points] * len(self.phases)
        return list(self.control_points)

    def problem(self) -> Problem:
        """The declared problem (built and checked once, when the spec is validated)."""
        if self._problem is None:
            model = load_model(self.model) if isinstance(self.model, str) else self.model
            self._problem = Problem(model=model, phases=self.phases, constraints=self.constraints,
                                    objectives=self.objectives, friction=self.friction,
                                    mass_scales=self.mass_scales)
        return self._problem

    def model_copy(self, *, update: dict | None = None, deep: bool = False) -> SpacetimeSpec:
        copy = super().model_copy(update=update, deep=deep)
        if update:
            copy._problem = None  # an edited copy declares another problem
        return copy


def _guess(spec: SpacetimeSpec, problem: Problem) -> Guess | None:
    if spec.guess is None:
        return None
    names = problem.model.coordinate_names()
    q = np.zeros((len(spec.guess.times), len(names)))
    for name, values in spec.guess.q.items():
        if name not in names:
            raise ValueError(f"guess.q: no coordinate named {name}; known: {names}")
        q[:, names.index(name)] = values
    return Guess(np.array(spec.guess.times), q)


def _handles(spec: SpacetimeSpec) -> list[Handle]:
    """A draggable handle for each point or centre-of-mass position a constraint asks for."""
    out = []
    for k, c in enumerate(spec.constraints):
        if c.type in ("point", "com") and c.position:
            position = [c.position.get(a, 0.0) for a in "xyz"]
            out.append(Handle(name=c.label() + f"_{k}", label=c.label(), position=position,
                              bind={a: f"constraints.{k}.position.{a}" for a in c.position if a in AXES}))
    return out


def _layout(spec: SpacetimeSpec) -> SplineLayout | None:
    return None if spec.transcription != "bspline" else default_layout(spec.problem(), spec.control_points_per_phase())


def prepare(spec: SpacetimeSpec) -> None:
    problem = spec.problem()
    if spec.refine is None:  # a refined solve builds each level's structure as it gets there
        engine.prepare(problem, spec.transcription, spec.solver, spec.max_iterations, _layout(spec))
    prepare_resimulation(problem.model)  # the validity check's replay


def resolve(spec: SpacetimeSpec, lookup: Lookup) -> SpacetimeSpec:
    """A window must lie in the motion of the warm_start job, which solved this same structure."""
    if spec.window is None or spec.warm_start is None:
        return spec
    found = lookup(spec.warm_start)
    if found is None or found.kind != "spacetime":
        raise SpecReferenceError(("warm_start",), f"no finished spacetime job {spec.warm_start!r} to re-solve a "
                                                  "window of")
    times = found.motion.get("times") or [0.0]
    if spec.window.t0 < times[0] or spec.window.t1 > times[-1]:
        raise SpecReferenceError(("window",), f"the window [{spec.window.t0}, {spec.window.t1}] s is not inside "
                                              f"the motion of job {spec.warm_start} ({times[0]} to {times[-1]} s)")
    structure = (found.motion.get("solver_state") or {}).get("structure")
    if structure != structure_key(spec.problem(), spec.transcription, _layout(spec)):
        raise SpecReferenceError(("warm_start",), f"job {spec.warm_start} solved another problem structure (its "
                                                  "transcription, phases, control points or the kinds of its "
                                                  "constraints differ); a window re-solves a result of this one")
    return spec


def solve(spec: SpacetimeSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: WarmStart | None = None) -> Solved:
    problem = spec.problem()
    validity: dict[str, float] = {}
    if spec.refine is not None:
        solution, levels = solve_refined(
            problem, control_points=spec.control_points_per_phase() or [max(4, p.steps // 4 + 3) for p in spec.phases],
            levels=spec.refine.levels, tolerance=spec.refine.tolerance, guess=_guess(spec, problem),
            max_iterations=spec.max_iterations, report=report, should_stop=should_stop)
        for k, level in enumerate(levels, start=1):
            validity[f"level_{k}_variables"] = level.variables
            validity[f"level_{k}_objective"] = level.objective
            validity[f"level_{k}_residual_Nm"] = level.residual
    else:
        window = None if spec.window is None else (spec.window.t0, spec.window.t1)
        solution = engine.solve(problem, transcription=spec.transcription, solver=spec.solver,
                                guess=_guess(spec, problem), warm_start=warm_start,
                                max_iterations=spec.max_iterations, layout=_layout(spec), window=window,
                                report=report, should_stop=should_stop)
    try:  # the torques re-simulated from the start on a 10x finer step (contact: the model's spring-damper ground)
        replay = resimulate(solution)
        validity["resimulated_end_error"] = float(np.max(np.abs(replay.q[-1] - solution.q[-1])))
    except (ValueError, RuntimeError):
        pass
    motion = solution_motion(solution, kind="spacetime", handles=_handles(spec), validity=validity)
    motion.ghosts += _missed_poses(spec, motion)
    return Solved(motion, solution.warm_start())


def _missed_poses(spec: SpacetimeSpec, motion: Motion) -> list[Ghost]:
    """Each pose constraint the result violates, as a ghost of the figure in that pose (the motion's own
    configuration at the violation's time, with the coordinates the constraint gives set to its values),
    held still, so a person sees the pose that was asked beside the one reached."""
    figure = Figure.of(spec.problem().model)
    times = np.asarray(motion.times)
    ghosts = []
    for c in spec.constraints:
        if c.type != "pose" or not c.q:
            continue
        label = c.label()
        missed = [v for v in motion.violated_constraints if v.name.startswith(f"{label} ") and v.time is not None]
        if not missed:
            continue
        at = missed[0].time
        k = int(np.argmin(np.abs(times - at)))
        q = np.array([motion.coordinates[name][k] for name in figure.coordinates])
        for name, value in c.q.items():
            q[figure.coordinates.index(name)] = value
        ghosts.append(figure_ghost(f"missed_{label}", f"missed pose {label} at t = {at:.3f} s", figure,
                                   np.tile(q, (len(times), 1))))
    return ghosts


KIND = TaskKind("spacetime", SpacetimeSpec, solve, prepare=prepare, resolve=resolve, warm_start=WarmStart)

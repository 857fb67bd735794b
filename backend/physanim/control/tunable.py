"""Tuning any controller by naming its numbers: a task's spec, the numbers to search, an objective.

A kind that can be tuned (a control graph, a tracking scene, a sensor-actuator network) offers a
`Tunable`: the numbers of its compiled step by name (graph numbers, gains, spring constants, network
weights: inputs of the step, so a candidate is a rollout with other values, never a new build), what
its rollout records (so the objective's terms are checked before anything runs), a problem that
travels to the pool's worker processes, and, for the best candidate, the spec to run again and its
Motion. A kind whose numbers have ranges (a network's) also says them (`limits`), and a tuned number's
bounds must lie inside. The objective is the house's one
vocabulary (control/objectives.py). The swimmer's gait is tuned by the `tune` task's own fields.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from physanim import cache
from physanim.control.objectives import ObjectiveTerm, check_terms
from physanim.control.pool import candidate_map
from physanim.control.tuning import TuneResult, cma_tune
from physanim.motion import Motion, SolverReport
from physanim.progress import ReportFn, StopFn, never_stop, no_report


class Tunable(Protocol):
    """What a kind offers to be tuned."""

    what: str  # how errors name it: "this control graph"

    def numbers(self) -> tuple[list[str], np.ndarray]:
        """Every number a candidate may set, by name, and its value in the spec."""

    def recorded(self) -> tuple[list[str], list[str]]:
        """What a rollout records: coordinate names (Z) and output names (Y), for check_terms."""

    def problem(self, index: list[int], terms: list[ObjectiveTerm]) -> Any:
        """A picklable problem whose evaluator() maps candidates (values of numbers()[index]) to objectives."""

    def tuned_spec(self, tuned: dict[str, float]) -> dict[str, Any]:
        """The spec of the kind with the tuned numbers in place (a job to run again)."""

    def motion(self, tuned: dict[str, float], solver: SolverReport) -> Motion:
        """The motion with the tuned numbers."""


def _graph(spec: dict[str, Any]) -> Tunable:
    from physanim.control.graph.tuning import GraphTunable
    return GraphTunable.of(spec)


def _tracking(spec: dict[str, Any]) -> Tunable:
    from physanim.control.tracking.tuning import TrackingTunable
    return TrackingTunable.of(spec)


def _san(spec: dict[str, Any]) -> Tunable:
    from physanim.control.san.tuning import SanTunable
    return SanTunable.of(spec)


# kind -> the Tunable of a spec of that kind (imported when asked: each pulls its whole subpackage)
TUNABLE_KINDS: dict[str, Callable[[dict[str, Any]], Tunable]] = {"control_graph": _graph, "tracking": _tracking,
                                                                  "san": _san}


class TunedNumber(BaseModel):
    """A number of the task to tune, by its name (a graph's 'thrust' or 'flight.hip.kp'; a tracking object's
    'arm.kp'; a network's 'weight.hip_f.foot_b'), searched within [lower, upper]."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    name: str = Field(min_length=1, max_length=200)
    lower: float = Field(ge=-1e6, le=1e6)
    upper: float = Field(ge=-1e6, le=1e6)

    @model_validator(mode="after")
    def _ordered(self) -> TunedNumber:
        if self.lower >= self.upper:
            raise ValueError(f"lower ({self.lower}) must be below upper ({self.upper})")
        return self


def tunable_of(spec: dict[str, Any]) -> Tunable:
    """The spec (its `kind` control_graph, tracking or san, default control_graph) as its kind's Tunable, declared
    once per process (a spec is validated several times on its way to a job)."""
    kind = str(spec.get("kind", "control_graph"))
    if kind not in TUNABLE_KINDS:
        raise ValueError(f"kind: a {kind!r} task has no numbers to tune; tunable kinds: {', '.join(TUNABLE_KINDS)}")
    body = {k: v for k, v in spec.items() if k != "kind"}
    try:
        return cache.memo("control.tunables", json.dumps(body, sort_keys=True) + kind,
                          lambda: TUNABLE_KINDS[kind](body), size=8)
    except ValueError as error:  # pydantic's ValidationError is one: say where inside the spec
        first = error.errors()[0] if hasattr(error, "errors") else {"loc": (), "msg": str(error)}
        where = ".".join(str(p) for p in first["loc"])
        message = str(first["msg"]).removeprefix("Value error, ")
        raise ValueError(f"{where}: {message}" if where else message) from None


class TaskTuning(BaseModel):
    """A task to tune: its spec (as a job of that kind takes it; `kind` control_graph, tracking or san, default
    control_graph), the numbers to search and the objective over one run of the spec."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    spec: dict[str, Any] = Field(description="a control_graph, tracking or san spec; its `kind` says which "
                                             "(default control_graph)")
    parameters: list[TunedNumber] = Field(min_length=1, max_length=32)
    objective: list[ObjectiveTerm] = Field(min_length=1, max_length=16, description="weighted terms, summed, minimized")

    @property
    def kind(self) -> str:
        return str(self.spec.get("kind", "control_graph"))

    def tunable(self) -> Tunable:
        return tunable_of(self.spec)

    @field_validator("spec")
    @classmethod
    def _declared(cls, spec: dict[str, Any]) -> dict[str, Any]:
        tunable_of(spec)
        return spec

    @field_validator("parameters")
    @classmethod
    def _known(cls, parameters: list[TunedNumber], info: ValidationInfo) -> list[TunedNumber]:
        if "spec" not in info.data:
            return parameters  # the spec was refused: that is the error to show
        tunable = tunable_of(info.data["spec"])
        names = tunable.numbers()[0]
        for k, p in enumerate(parameters):
            if p.name not in names:
                raise ValueError(f"item {k}: {p.name!r} is not a number of {tunable.what}; known: {', '.join(names)}")
        ranges = getattr(tunable, "limits", dict)()  # a kind whose numbers have ranges (a network's) says them
        for k, p in enumerate(parameters):
            lo, hi = ranges.get(p.name, (-np.inf, np.inf))
            if p.lower < lo or p.upper > hi:
                raise ValueError(f"item {k}: {p.name} lies in [{lo:g}, {hi:g}]; bounds [{p.lower:g}, {p.upper:g}] "
                                 "reach outside it")
        tuned = [p.name for p in parameters]
        if len(set(tuned)) != len(tuned):
            raise ValueError(f"each number may be tuned once; got {tuned}")
        return parameters

    @field_validator("objective")
    @classmethod
    def _measurable(cls, terms: list[ObjectiveTerm], info: ValidationInfo) -> list[ObjectiveTerm]:
        if "spec" in info.data:
            tunable = tunable_of(info.data["spec"])
            check_terms(terms, *tunable.recorded(), tunable.what)
        return terms


@dataclass
class TaskSearch:
    tuned: dict[str, float]  # the tuned numbers by name
    spec: dict[str, Any]  # the task's spec with them in place
    result: TuneResult


def tune_task(tuning: TaskTuning, *, generations: int, population: int | None, sigma: float, seed: int,
              processes: int, report: ReportFn = no_report, should_stop: StopFn = never_stop) -> TaskSearch:
    """CMA-ES over the named numbers; each generation's rollouts on `processes` worker processes."""
    tunable = tuning.tunable()
    names, p0 = tunable.numbers()
    index = [names.index(p.name) for p in tuning.parameters]
    lower = np.array([p.lower for p in tuning.parameters])
    upper = np.array([p.upper for p in tuning.parameters])
    with candidate_map(tunable.problem(index, tuning.objective), processes) as evaluate:
        result = cma_tune(evaluate, x0=np.clip(p0[index], lower, upper), lower=lower, upper=upper, sigma0=sigma,
                          population=population, generations=generations, seed=seed, report=report,
                          should_stop=should_stop)
    tuned = {p.name: float(x) for p, x in zip(tuning.parameters, result.x, strict=True)}
    return TaskSearch(tuned=tuned, spec={"kind": tuning.kind, **tunable.tuned_spec(tuned)}, result=result)

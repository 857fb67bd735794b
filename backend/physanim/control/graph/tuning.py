"""A control graph as a tunable task (control/tunable.py): its numbers, its rollouts for candidates, its result.

Every number of a graph is an entry of one named parameter vector (compile.parameter_table), an
input of the compiled step, so a candidate is a rollout with other values and never a new build.
A rollout is recorded as the objectives read any rollout (control/objectives.py): states after each
step, and per step the actuator torques, the centre of mass and the heading (a planar figure faces
+x). A rollout that diverges is simply a bad candidate. Each worker process of the pool builds the
graph's step from the scenario once (the C code comes from the on-disk compile cache).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from physanim.control.graph import scenario as graphs
from physanim.control.graph.scenario import GraphScenario
from physanim.control.objectives import DIVERGED, ObjectiveTerm, evaluate_terms, needs
from physanim.control.recording import RECORDED, articulated_recording
from physanim.dynamics.figure import Figure
from physanim.motion import Motion, SolverReport


@dataclass
class GraphProblem:
    """What a worker process needs to roll a graph out for candidates: travels as a pickle."""

    spec: dict[str, Any]  # the graph scenario (JSON-able)
    p0: np.ndarray  # the whole parameter vector, untuned entries in place
    index: list[int]  # the entries a candidate sets, in its order
    terms: list[ObjectiveTerm]

    def evaluator(self) -> GraphEvaluator:
        return GraphEvaluator(self)


class GraphEvaluator:
    """Rollouts of one graph problem in this process (the graph's step built here, once)."""

    def __init__(self, problem: GraphProblem):
        self.problem = problem
        self.spec = GraphScenario.model_validate(problem.spec)
        graphs.rollout_of(self.spec)
        self.com = any("com" in needs(t) for t in problem.terms)

    def parameters(self, x: np.ndarray) -> np.ndarray:
        p = self.problem.p0.copy()
        p[self.problem.index] = np.asarray(x, dtype=float)
        return p

    def objective(self, x: np.ndarray) -> float:
        run = graphs.run(self.spec, parameters=self.parameters(x))
        if run.status != "succeeded" or run.steps < 2:
            return DIVERGED
        figure = Figure.of(self.spec.model)
        return evaluate_terms(self.problem.terms, *articulated_recording(figure, self.spec.dt, run, slice(0, figure.nu),
                                                                          self.com))

    def map(self, xs: list[np.ndarray]) -> list[float]:
        return [self.objective(x) for x in xs]


class GraphTunable:
    """A control_graph spec's numbers: every entry of the graph's parameter vector."""

    what = "this control graph"

    def __init__(self, spec: dict[str, Any], scenario: GraphScenario):
        self.spec, self.scenario = spec, scenario

    @classmethod
    def of(cls, spec: dict[str, Any]) -> GraphTunable:
        return cls(spec, GraphScenario.model_validate({k: v for k, v in spec.items() if k != "output_every"}))

    def numbers(self) -> tuple[list[str], np.ndarray]:
        return graphs.parameter_vector(self.scenario)

    def recorded(self) -> tuple[list[str], list[str]]:
        return list(self.scenario.model.coordinate_names()), RECORDED

    def problem(self, index: list[int], terms: list[ObjectiveTerm]) -> GraphProblem:
        return GraphProblem(spec=self.scenario.model_dump(mode="json"), p0=self.numbers()[1], index=index, terms=terms)

    def tuned_spec(self, tuned: dict[str, float]) -> dict[str, Any]:
        return {**self.spec, "parameters": {**self.spec.get("parameters", {}), **tuned}}

    def motion(self, tuned: dict[str, float], solver: SolverReport) -> Motion:
        best = self.scenario.model_copy(update={"parameters": {**self.scenario.parameters, **tuned}})
        return graphs.graph_motion(best, graphs.run(best), kind="tune", every=self.spec.get("output_every"),
                                   solver=solver)

"""A sensor-actuator network as a tunable task (control/tunable.py): its weights, thresholds and delays by name.

A network's numbers are inputs of its creature's compiled step (network.Layout.pack), so a candidate is a
trial with other values, never a new build. They are named by the nodes they join, as the network's
`nodes` name them: 'weight.<node>.<source>' (the weight of the edge from `source` into `node`),
'threshold.<node>', 'delay.<node>' (s) and 'hysteresis'. Each keeps its range (weights and thresholds in
[-2, 2], delays in [0.05, 1] s): a tuned number's bounds must lie inside it, so every candidate is a
network the `san` task takes. A trial is recorded as the objectives read an articulated run (applied
torques, centre of mass, heading); whether the creature fell is the objective's to say (a `height` term)
and the tuned trial's to report.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np

from physanim.control.objectives import DIVERGED, ObjectiveTerm, evaluate_terms, needs
from physanim.control.recording import RECORDED, articulated_recording
from physanim.control.san import run as trials
from physanim.control.san.network import (
    DELAY_RANGE,
    HYSTERESIS_RANGE,
    THRESHOLD_RANGE,
    WEIGHT_RANGE,
    Layout,
    Network,
    node_names,
)
from physanim.control.san.run import SanTrial
from physanim.control.san.search import SanEvaluator
from physanim.dynamics.figure import Figure
from physanim.motion import Motion, SolverReport
from physanim.simulation import drive


def number_names(trial: SanTrial, layout: Layout) -> list[str]:
    """The name of every entry of the packed network, in its order."""
    c = trial.creature
    nodes = node_names(c.sensor_names, layout.hidden, c.servo_names)
    acting = nodes[layout.sensors:]  # the rows: hidden, then actuator nodes
    return ([f"weight.{target}.{source}" for target in acting for source in nodes]
            + [f"threshold.{n}" for n in acting] + [f"delay.{n}" for n in acting] + ["hysteresis"])


RANGES = {"weight": WEIGHT_RANGE, "threshold": THRESHOLD_RANGE, "delay": DELAY_RANGE,
          "hysteresis": HYSTERESIS_RANGE}


def number_range(name: str) -> tuple[float, float]:
    return RANGES[name.split(".", 1)[0]]


@dataclass
class SanTuneProblem:
    """What a worker process needs to run trials of candidates: travels as a pickle."""

    trial: dict[str, Any]  # the SanTrial (JSON-able)
    hidden: int
    p0: np.ndarray  # the packed network, untuned entries in place
    index: list[int]  # the entries a candidate sets, in its order
    terms: list[ObjectiveTerm]

    def evaluator(self) -> SanTuneEvaluator:
        return SanTuneEvaluator(self)


class SanTuneEvaluator(SanEvaluator):
    """Trials of one creature's candidates in this process: the search's evaluator (its step compiled here
    once), scored by the objective instead of the distance."""

    def __init__(self, problem: SanTuneProblem):
        super().__init__(problem)
        self.problem = problem
        self.figure = Figure.of(self.trial.creature.model)
        self.com = any("com" in needs(t) for t in problem.terms)

    def objective(self, x: np.ndarray) -> float:
        p = self.problem.p0.copy()
        p[self.problem.index] = np.asarray(x, dtype=float)
        run = drive(self.rollout, self.z0, p, n=self.trial.steps, dt=self.trial.dt)
        if run.status != "succeeded" or run.steps < 2 or not np.isfinite(run.x).all():
            return DIVERGED
        controls = self.rollout.step.y["controls"]
        return evaluate_terms(self.problem.terms, *articulated_recording(self.figure, self.trial.dt, run, controls,
                                                                          self.com))

    def map(self, xs: list[np.ndarray]) -> list[float]:
        return [self.objective(x) for x in xs]


class SanTunable:
    """A `san` spec's network: every weight, threshold and delay of it, and its hysteresis."""

    what = "this network"

    def __init__(self, spec: dict[str, Any], trial: SanTrial, network: Network):
        self.spec, self.trial, self.network = spec, trial, network
        self.layout = trials.layout_of(trial, network.hidden)
        self.names = number_names(trial, self.layout)
        if len(set(self.names)) != len(self.names):
            raise ValueError("creature: a sensor and a servo share a name, so the network's numbers cannot be "
                             "named by their nodes; rename one")

    @classmethod
    def of(cls, spec: dict[str, Any]) -> SanTunable:
        if spec.get("search") is not None or "network" not in spec:
            raise ValueError("network: a tune takes the network to tune (a search's solver_state.network); a spec "
                             "that searches for one has no numbers yet")
        body = {k: v for k, v in spec.items() if k not in ("network", "output_every", "search")}
        trial = SanTrial.model_validate(body)
        network = Network.model_validate(spec["network"])
        misfits = network.misfits(trial.creature.sensor_names, trial.creature.servo_names)
        if misfits:
            loc, _, message = misfits[0]
            raise ValueError(f"network.{'.'.join(map(str, loc))}: {message}")
        return cls(spec, trial, network)

    def numbers(self) -> tuple[list[str], np.ndarray]:
        return list(self.names), self.layout.pack(self.network)

    def limits(self) -> dict[str, tuple[float, float]]:
        """Each number's range: a tuned number's bounds lie inside it."""
        return {name: number_range(name) for name in self.names}

    def recorded(self) -> tuple[list[str], list[str]]:
        return list(self.trial.creature.model.coordinate_names()), RECORDED

    def problem(self, index: list[int], terms: list[ObjectiveTerm]) -> SanTuneProblem:
        return SanTuneProblem(trial=self.trial.model_dump(mode="json"), hidden=self.network.hidden,
                              p0=self.numbers()[1], index=index, terms=terms)

    def tuned_network(self, tuned: dict[str, float]) -> Network:
        p = self.numbers()[1]
        for name, value in tuned.items():
            p[self.names.index(name)] = value
        return self.layout.unpack(p)

    def tuned_spec(self, tuned: dict[str, float]) -> dict[str, Any]:
        spec = copy.deepcopy(self.spec)
        spec["network"] = self.tuned_network(tuned).model_copy(update={"nodes": self.network.nodes}).model_dump(
            mode="json", exclude_none=True)
        return spec

    def motion(self, tuned: dict[str, float], solver: SolverReport) -> Motion:
        """The tuned network's trial; the solver's return status says what it did (travelled, or fell)."""
        network = self.tuned_network(tuned)
        run = trials.trial_run(self.trial, network)
        state, validity, did = trials.trial_record(self.trial, network, run)
        solver = solver.model_copy(update={"return_status": f"{solver.return_status}; the tuned network {did}"})
        return trials.san_motion(self.trial, network, run, kind="tune", solver=solver,
                                 every=self.spec.get("output_every"), validity=validity, solver_state=state)

"""A control graph run in segments whose numbers change: the supervisor's and the skill calibration's rollout.

The graph's numbers are an input of the compiled step (scenario.parameter_vector), and the graph's own state
(active state, time in it, the clock, memories) is part of the simulated state, so a segment with other
numbers simply continues from the last state of the one before: no rebuild, no reset of the state machine.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from physanim.control.graph.scenario import GraphScenario, initial_state, parameter_vector, rollout_of
from physanim.simulation import Run, drive


class SegmentedRun:
    """Segments of one scenario's compiled rollout, each with its own parameter overrides, back to back."""

    def __init__(self, scenario: GraphScenario):
        self.scenario = scenario
        self.rollout = rollout_of(scenario)
        self.names, self.base = parameter_vector(scenario)
        self._index = {n: k for k, n in enumerate(self.names)}
        self.states: list[np.ndarray] = [initial_state(scenario)[None, :]]
        self.outputs: list[np.ndarray] = []
        self.status, self.message = "succeeded", ""

    @property
    def state(self) -> np.ndarray:
        """The current simulated state z = [q; v; graph state index; time in state; t; memories]."""
        return self.states[-1][-1]

    @property
    def steps(self) -> int:
        return sum(len(y) for y in self.outputs)

    def vector(self, overrides: Mapping[str, float]) -> np.ndarray:
        """The scenario's parameter vector with some numbers replaced by name."""
        p = self.base.copy()
        for name, value in overrides.items():
            p[self._index[name]] = value
        return p

    def advance(self, overrides: Mapping[str, float], steps: int) -> Run:
        """`steps` more steps with these numbers; a run that blows up ends the whole run as failed."""
        t0 = self.steps * self.scenario.dt
        part = drive(self.rollout, self.state, self.vector(overrides), n=steps, t0=t0, dt=self.scenario.dt,
                     segment=max(steps, 1))
        self.states.append(part.x[1:])
        self.outputs.append(part.y)
        if part.status != "succeeded":
            self.status, self.message = part.status, part.message
        return part

    def run(self) -> Run:
        """Everything so far as one Run (states from z0, each step's outputs)."""
        ny = self.rollout.ny
        y = np.vstack(self.outputs) if self.outputs else np.zeros((0, ny))
        message = self.message or f"completed {len(y)} steps"
        return Run(np.vstack(self.states), y, self.status, message)

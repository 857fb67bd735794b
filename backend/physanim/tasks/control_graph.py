"""The `control_graph` task: a figure driven by a state machine of control laws (Hodgins et al. 1995's
"different control laws ... according to the current state"), simulated from an initial state.

The run is declared by control/graph/scenario.py (the graph inline or a preset, its numbers, the
start, pushes); it compiles with the dynamics into one step rolled out in C. The Motion:
coordinates, actuator forces, contact forces (contact:<point>:normal|tangent_x), body poses; the
graph (states, edges), the active state per sample and every transition taken in Motion.graph; in
solver_state the flat parameter vector by name, {"parameters": {name: value}}.
"""

from __future__ import annotations

import time
from typing import Any, Literal

from pydantic import Field, model_validator

from physanim.control.graph import scenario as graphs
from physanim.control.graph.scenario import GraphScenario
from physanim.dynamics.figure import Figure
from physanim.motion.build import step_report
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.simulation.validity import blown_up
from physanim.tasks.base import Solved, SpecBase, TaskKind, with_examples
from physanim.tasks.fields import check_result_size


class ControlGraphSpec(GraphScenario, SpecBase):
    """Simulate a figure under a control graph: states with PD, attitude, thrust and foot-placement laws."""

    model_config = with_examples({"kind": "control_graph", "graph": "raibert_hopper", "parameters": {"speed": 0.5},
                                  "q0": {"base_y": 0.8}, "duration": 5.0})

    kind: Literal["control_graph"]
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

    @model_validator(mode="after")
    def _result_fits(self) -> ControlGraphSpec:
        check_result_size("ControlGraphSpec", self.steps, self.output_every, self.model)
        return self


def prepare(spec: ControlGraphSpec) -> None:
    graphs.rollout_of(spec)


def solve(spec: ControlGraphSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None, kind: str = "control_graph") -> Solved:
    started = time.perf_counter()
    graphs.rollout_of(spec)
    setup = time.perf_counter() - started
    run = graphs.run(spec, report=report, should_stop=should_stop)
    status, said = run.status, run.message
    step, contacts = graphs.rollout_of(spec).step, graphs.plant_of(spec).contacts
    forces = run.y[:, step.y["contact_force"]].reshape(run.steps, len(contacts), 3)
    blow_up = blown_up(Figure.of(spec.model), contacts, forces, spec.dt)
    if blow_up is not None:  # never a succeeded run without a word
        status, said = "failed", blow_up
    solver = step_report(f"control-graph-{spec.integrator}", status, run.steps, time.perf_counter() - started, said)
    solver.setup_s = setup
    return Solved(graphs.graph_motion(spec, run, kind=kind, every=spec.output_every, solver=solver))


KIND = TaskKind("control_graph", ControlGraphSpec, solve, prepare=prepare)

"""The `san` task: a creature driven by a sensor-actuator network (van de Panne & Fiume 1993), either a
given network run again or a network searched for.

With `network`, one trial of it. With `search` (or neither), a search (control/san/search.py): phase 1
generate and test, phase 2 fine tuning; progress per batch or round (best, mean); cancellable. The
Motion is the trial of the network (the best found): coordinates, servo torques, contact forces, poses,
and in Motion.network the network drawn (nodes, weighted edges) with each node's output per sample.
solver_state: {"network": the network as a reusable spec's `network` (its nodes named), "outcome":
distance, body lengths, fall, "gait": per foot touchdowns per second and duty factor, and for a search
"search": its history, evaluations and phase 1's best}. A creature that fell is said in the solver's
return status and in validity (`fell` 1).
"""

from __future__ import annotations

import time
from typing import Any, Literal

from pydantic import Field, model_validator

from physanim.control.pool import available_cores
from physanim.control.san.network import Network
from physanim.control.san.run import SanTrial, rollout_of, san_motion, trial_record, trial_run
from physanim.control.san.search import SearchSettings, search
from physanim.models.checks import FieldErrors
from physanim.motion.build import step_report
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks.base import Solved, SpecBase, TaskKind, with_examples


class SanSpec(SanTrial, SpecBase):
    """Run a sensor-actuator network on a creature, or search for one that moves it forward."""

    model_config = with_examples({"kind": "san", "creature": "quadruped",
                                  "search": {"seed": 3, "random": 100, "iterations": 10}})

    kind: Literal["san"]
    network: Network | None = Field(default=None, description="a network to run (a found one: a search's "
                                    "solver_state.network); without it, a network is searched for")
    search: SearchSettings | None = Field(default=None, description="how to search (default settings if neither "
                                          "this nor `network` is given)")
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

    @model_validator(mode="after")
    def _fits(self) -> SanSpec:
        if self.network is not None and self.search is not None:
            raise ValueError("give a `network` to run or `search` settings to find one, not both")
        errors = FieldErrors()
        c = self.creature
        if self.network is not None:
            for loc, value, message in self.network.misfits(c.sensor_names, c.servo_names):
                errors.add(("network", *loc), value, "network_misfit", message)
        errors.raise_if_any("SanSpec")
        return self

    @property
    def hidden(self) -> int:
        if self.network is not None:
            return self.network.hidden
        settings = self.search or SearchSettings()
        return self.creature.hidden if settings.hidden is None else settings.hidden


def prepare(spec: SanSpec) -> None:
    rollout_of(spec, spec.hidden)


def solve(spec: SanSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    started = time.perf_counter()
    rollout_of(spec, spec.hidden)
    setup = time.perf_counter() - started
    searched: dict[str, Any] = {}
    if spec.network is not None:
        network, status, name = spec.network, "succeeded", f"san-{spec.integrator}"
    else:
        settings = spec.search or SearchSettings()
        found = search(spec, settings, processes=settings.processes or available_cores(), report=report,
                       should_stop=should_stop)
        network, status, name = found.network, found.status, f"san-search-{settings.method}"
        searched = {"score": found.score, "random_best": found.random_best, "evaluations": found.evaluations,
                    "history": found.history}
    given = spec.network is not None  # a run of it (progress per segment) or a search's best, run once more
    run = trial_run(spec, network, report=report if given else no_report,
                    should_stop=should_stop if given else never_stop)
    state, validity, status_said = trial_record(spec, network, run)
    if run.status != "succeeded":
        status, status_said = run.status, f"{run.message}; {status_said}"
    if searched:
        state["search"] = searched
    solver = step_report(name, status, run.steps, time.perf_counter() - started, status_said)
    solver.setup_s = setup
    if searched:
        solver.iterations, solver.objective = searched["evaluations"], searched["score"]
    return Solved(san_motion(spec, network, run, kind="san", solver=solver, every=spec.output_every,
                             validity=validity, solver_state=state))


KIND = TaskKind("san", SanSpec, solve, prepare=prepare)

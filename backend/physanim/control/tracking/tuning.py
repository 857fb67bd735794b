"""A tracking scene as a tunable task (control/tunable.py): its gains and coordination constants by name.

The scene's compiled loop takes every gain, spring and separation constant as a parameter input
(scene.py), so a candidate is the same loop's rollout with other numbers. The numbers are named as
the loop names them: '<object>.kp' and '<object>.kd' for a servo (a figure's `gains`, a particle's
`servo`), 'attach<k>.stiffness' and 'attach<k>.damping', 'separation.radius' and
'separation.stiffness'. A rollout records the torques and every tracked object's error
('error:<object>'), which the objectives' `tracking` term reads.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from physanim.control.objectives import Layout, ObjectiveTerm
from physanim.control.pool import RolloutProblem
from physanim.control.tracking.declaration import TrackingScenario
from physanim.control.tracking.run import initial_state, loop_parameters, references, run_scene
from physanim.control.tracking.scene import Scene, build_scene
from physanim.motion import Motion, SolverReport
from physanim.progress import never_stop, no_report


class TrackingTunable:
    """A tracking spec's numbers: the servo gains of its tracked objects and its coordination constants."""

    what = "this tracking scene"

    def __init__(self, spec: dict[str, Any], scenario: TrackingScenario):
        self.spec, self.scenario = spec, scenario
        self.scene: Scene = build_scene(scenario)
        values = loop_parameters(self.scene, scenario)
        self.values = {name: float(v) for name, v in values.items() if np.ndim(v) == 0}

    @classmethod
    def of(cls, spec: dict[str, Any]) -> TrackingTunable:
        scenario = TrackingScenario.model_validate({k: v for k, v in spec.items() if k != "kind"})
        for k, obj in enumerate(scenario.objects):
            if getattr(obj, "controller", None) == "lqr":
                raise ValueError(f"objects.{k}.controller: an 'lqr' replay's gains are designed along its "
                                 "reference (tracking.lqr sets their cost), not tuned")
            reference = getattr(obj, "reference", None)
            if reference is not None and not reference.resolved:
                raise ValueError(f"objects.{k}.reference.job: give the reference's samples inside a tune spec "
                                 "(a job's Motion is copied in for tracking jobs only)")
        return cls(spec, scenario)

    def numbers(self) -> tuple[list[str], np.ndarray]:
        return list(self.values), np.array(list(self.values.values()), dtype=float)

    def recorded(self) -> tuple[list[str], list[str]]:
        return list(self.scene.model.coordinate_names()), list(self.scene.loop.y_layout())

    def problem(self, index: list[int], terms: list[ObjectiveTerm]) -> RolloutProblem:
        loop, names = self.scene.loop, self.numbers()[0]
        n = int(round(self.scenario.duration / loop.dt))
        W = loop.inputs(n, references(self.scene, self.scenario),
                        loop.parameter_vector(loop_parameters(self.scene, self.scenario)))
        # a gain is one number of the spec and one entry per servoed coordinate in the loop's parameters
        blocks = [range(loop.p_slices[names[i]].start, loop.p_slices[names[i]].stop) for i in index]
        layout = Layout(dt=loop.dt, y=loop.y_layout(),
                        coordinates={c: k for k, c in enumerate(self.scene.model.coordinate_names())})
        problem = loop.problem(initial_state(self.scene, self.scenario), W, [e for b in blocks for e in b], terms,
                               layout)
        problem.sources = np.array([k for k, b in enumerate(blocks) for _ in b], dtype=int)
        return problem

    def tuned_spec(self, tuned: dict[str, float]) -> dict[str, Any]:
        spec = copy.deepcopy(self.spec)
        objects = {o["name"]: o for o in spec["objects"]}
        declared = {o.name: o for o in self.scenario.objects}
        rules = spec.get("coordination", [])
        for name, value in tuned.items():
            owner, number = name.rsplit(".", 1)
            if owner in objects:
                obj, field = objects[owner], "servo" if objects[owner]["type"] == "particle" else "gains"
                # both gains written: an object's default gains differ from a Gains' own defaults
                obj[field] = {**getattr(declared[owner], field).model_dump(), **obj.get(field, {}), number: value}
            elif owner == "separation":
                next(r for r in rules if r["type"] == "separation")[number] = value
            else:  # attach<k>: the k-th rule
                rules[int(owner.removeprefix("attach"))][number] = value
        return spec

    def motion(self, tuned: dict[str, float], solver: SolverReport) -> Motion:
        scenario = TrackingScenario.model_validate({k: v for k, v in self.tuned_spec(tuned).items() if k != "kind"})
        motion = run_scene(build_scene(scenario), scenario, report=no_report, should_stop=never_stop, started=0.0)
        return motion.model_copy(update={"kind": "tune", "solver": solver})

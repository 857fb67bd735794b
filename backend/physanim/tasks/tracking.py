"""The `tracking` task: dynamic objects follow invisible targets, each with its controller, together.

The scene (objects, coordination rules) is declared in control/tracking/declaration.py; all objects
are merged into one model and simulated as one closed loop (control/tracking/scene.py, run.py). The
result reports each object's tracking error over time (in the Motion's `forces` as `error:<name>`,
beside the torques) and its RMS, largest and final values in `validity`. A figure may track another
job's motion (`reference.job`): its coordinates (and torques) are copied into the spec when the job is
submitted. A figure with controller `lqr` is a closed-loop replay of such a motion on any figure
(control/tracking/replay.py): alone in its scene, with the open-loop replay and the reference as ghosts.
"""

from __future__ import annotations

import time
from typing import Any, Literal

from physanim.control.tracking.declaration import MotionReference, TrackingScenario
from physanim.control.tracking.replay import replay_figure, replay_plant
from physanim.control.tracking.run import run_scene
from physanim.control.tracking.scene import build_scene
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks.base import Lookup, Solved, SpecBase, SpecReferenceError, TaskKind, with_examples


class TrackingSpec(TrackingScenario, SpecBase):
    """Objects follow invisible targets; the rules say how they keep together."""

    model_config = with_examples({
        "kind": "tracking", "duration": 3.0, "objects": [
            {"type": "figure", "name": "arm", "model": "double_pendulum", "controller": "computed_torque",
             "gains": {"kp": 400, "kd": 40},
             "joints": {"shoulder": {"keyframes": [{"time": 0, "value": [0]}, {"time": 1, "value": [1.2]},
                                                    {"time": 3, "value": [-0.6]}]},
                        "elbow": {"keyframes": [{"time": 0, "value": [0]}, {"time": 1.5, "value": [-1.5]},
                                                 {"time": 3, "value": [0]}]}}}]})

    kind: Literal["tracking"]


def prepare(spec: TrackingSpec) -> None:
    if spec.replayed is not None:
        replay_plant(spec.replayed.model, spec.dt)
    else:
        build_scene(spec)


def solve(spec: TrackingSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    for k, obj in enumerate(spec.objects):
        if getattr(obj, "reference", None) is not None and not obj.reference.resolved:
            raise ValueError(f"objects.{k}.reference.job: a job's Motion is copied in by the server when the job "
                             "is submitted (POST /api/jobs); without one, give the reference's times and coordinates")
    started = time.perf_counter()
    if spec.replayed is not None:
        return Solved(replay_figure(spec, report=report, should_stop=should_stop, started=started))
    return Solved(run_scene(build_scene(spec), spec, report=report, should_stop=should_stop, started=started))


def resolve(spec: TrackingSpec, lookup: Lookup) -> TrackingSpec:
    """The spec with every `reference.job` replaced by that job's Motion coordinates (the figure's own)."""
    objects = list(spec.objects)
    for k, obj in enumerate(objects):
        ref = getattr(obj, "reference", None)
        if ref is None or ref.resolved:
            continue
        loc = ("objects", k, "reference", "job")
        found = lookup(ref.job or "")
        if found is None:
            raise SpecReferenceError(loc, f"no finished job {ref.job!r} with a Motion to track")
        names = obj.model.coordinate_names()
        coordinates = {n: v for n, v in (found.motion.get("coordinates") or {}).items() if n in names}
        if not coordinates:
            raise SpecReferenceError(loc, f"the Motion of job {ref.job!r} has none of the coordinates of model "
                                           f"'{obj.model.name}' ({', '.join(names)})")
        reference = MotionReference(job=ref.job, times=found.motion["times"], coordinates=coordinates,
                                    interpolation=ref.interpolation, torques=_torques(obj.model, found.motion))
        objects[k] = obj.model_copy(update={"reference": reference})
    # validated again as a whole: the copied coordinates meet the same checks as samples typed in
    return TrackingSpec.model_validate({**spec.model_dump(mode="json"),
                                        "objects": [o.model_dump(mode="json") for o in objects]})


def _torques(model: Any, motion: dict[str, Any]) -> dict[str, list[float]] | None:
    """The Motion's torque of each actuator of the model: by the actuator's name (simulations, spacetime), or
    by its joint's (inverse dynamics names generalized forces by coordinate); None when it has none."""
    forces = motion.get("forces") or {}
    out = {a.name: forces.get(a.name, forces.get(a.joint)) for a in model.actuators}
    return {k: v for k, v in out.items() if v is not None} or None


KIND = TaskKind("tracking", TrackingSpec, solve, prepare=prepare, resolve=resolve)

"""Running a tracking scene: its targets, gains and start as numbers for the compiled loop, and the Motion."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from physanim.control.paths import sample_curve
from physanim.control.recording import full_trajectory, motion_from_rollout
from physanim.control.tracking.declaration import TrackingScenario
from physanim.control.tracking.scene import Scene
from physanim.motion import Ghost, Handle, Motion, SolverReport
from physanim.motion.build import figure_ghost
from physanim.progress import ReportFn, StopFn
from physanim.simulation import drive


def references(scene: Scene, spec: TrackingScenario) -> dict[str, Any]:
    """Per tracked object, a function of time -> (value, rate, acceleration) of its target."""
    objects = {o.name: o for o in spec.objects}
    leaders = {m: (r.leader, np.asarray(off)) for r in spec.coordination if r.type == "formation"
               for m, off in r.offsets.items()}
    refs = {}
    for name in scene.tracked:
        o = objects[name]
        if o.type == "particle":
            leader, offset = leaders.get(name, (name, np.zeros(3)))
            path = objects[leader].target

            def point(t, path=path, offset=offset):  # noqa: ANN001, ANN202
                value, rate, accel = path.sample(t)
                return value + offset, rate, accel
            refs[name] = point
        elif o.controller == "cartesian":
            refs[name] = o.end_effector.target.sample
        else:
            refs[name] = _joint_reference(o)
    return refs


def _joint_reference(fig: Any) -> Any:
    coords = fig.model.coordinate_names()

    def sample(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        out = [np.zeros((len(t), len(coords))) for _ in range(3)]
        for k, c in enumerate(coords):
            if fig.joints and c in fig.joints:
                parts = fig.joints[c].sample(t)
            elif fig.reference and c in fig.reference.coordinates:
                parts = sample_curve(np.asarray(fig.reference.times), np.asarray(fig.reference.coordinates[c])[:, None],
                                     t, fig.reference.interpolation)
            else:
                parts = (np.full((len(t), 1), fig.q0.get(c, 0.0)), np.zeros((len(t), 1)), np.zeros((len(t), 1)))
            for j in range(3):
                out[j][:, k] = parts[j][:, 0]
        return out[0], out[1], out[2]
    return sample


def loop_parameters(scene: Scene, spec: TrackingScenario) -> dict[str, Any]:
    values: dict[str, Any] = {}
    for o in spec.objects:
        if o.name not in scene.tracked:
            continue
        gains = o.servo if o.type == "particle" else o.gains
        values[f"{o.name}.kp"], values[f"{o.name}.kd"] = gains.kp, gains.kd
        if o.type == "particle":  # hold its own weight
            values[f"{o.name}.bias"] = [0.0, -o.mass * spec.gravity, 0.0]
    for k, r in enumerate(spec.coordination):
        if r.type == "attach":
            values[f"attach{k}.stiffness"], values[f"attach{k}.damping"] = r.stiffness, r.damping
        elif r.type == "separation" and scene.separation:
            values["separation.radius"], values["separation.stiffness"] = r.radius, r.stiffness
    return values


def initial_state(scene: Scene, spec: TrackingScenario) -> np.ndarray:
    names = scene.model.coordinate_names()
    q0, v0 = np.zeros(scene.model.nq), np.zeros(scene.model.nv)
    for o in spec.objects:
        if o.type == "particle":
            for k, axis in enumerate("xyz"):
                q0[names.index(f"{o.name}.{axis}")], v0[names.index(f"{o.name}.{axis}")] = o.start[k], o.velocity[k]
        else:
            for c, value in o.q0.items():
                q0[names.index(f"{o.name}.{c}")] = value
    return scene.loop.initial_state(q0, v0)


def _handles(spec: TrackingScenario) -> list[Handle]:
    handles = []
    for i, o in enumerate(spec.objects):
        path, field_path = (o.target, f"objects.{i}.target") if o.type == "particle" else \
            (o.end_effector.target, f"objects.{i}.end_effector.target") if o.end_effector else (None, "")
        for j, key in enumerate(path.keyframes if path else []):
            handles.append(Handle(name=f"{o.name}.target.{j}", label=f"{o.name} @ {key.time:g} s",
                                  position=list(key.value),
                                  bind={a: f"{field_path}.keyframes.{j}.value.{k}" for k, a in enumerate("xyz")}))
    return handles


def run_scene(scene: Scene, spec: TrackingScenario, *, report: ReportFn, should_stop: StopFn,
              started: float) -> Motion:
    loop = scene.loop
    n = int(round(spec.duration / loop.dt))
    refs, params = references(scene, spec), loop.parameter_vector(loop_parameters(scene, spec))
    W = loop.inputs(n, refs, params)
    z0 = initial_state(scene, spec)
    # report and look at the stop flag every simulated second
    run = drive(loop.compiled, z0, W, dt=loop.dt, report=report, should_stop=should_stop,
                segment=max(1, int(round(1.0 / loop.dt))))
    Z = run.x[1:]
    w_end = loop.inputs(1, refs, params, start=len(Z) * loop.dt)[0]
    times, states, outputs = full_trajectory(loop, z0, W[:len(Z)], Z, run.y, w_end)
    ys = loop.y_layout()
    series = {name: outputs[:, ys[name][0]] for name in ys if name != "torque"}
    validity: dict[str, float] = {}
    for name, units in scene.tracked.items():
        e = series[f"error:{name}"]
        validity |= {f"{name}.rms_error_{units}": float(np.sqrt(np.mean(e**2))),
                     f"{name}.max_error_{units}": float(np.max(e)), f"{name}.final_error_{units}": float(e[-1])}
    for a in scene.attachments:
        validity[f"{a}.max_stretch_m"] = float(np.max(series[f"stretch:{a}"]))
    if scene.separation:
        validity["min_separation_m"] = float(np.min(series["min_separation"]))
    solver = SolverReport(name="closed-loop simulation", status=run.status, iterations=run.steps,
                          return_status="done" if run.status == "succeeded" else run.message,
                          wall_time_s=time.perf_counter() - started)
    motion = motion_from_rollout(kind="tracking", loop=loop, times=times, states=states, outputs=outputs,
                                 solver=solver, series=series, validity=validity, handles=_handles(spec))
    motion.ghosts += targets_ghost(scene, spec, refs, motion)
    return motion


def targets_ghost(scene: Scene, spec: TrackingScenario, refs: dict[str, Any], motion: Motion) -> list[Ghost]:
    """The invisible targets made visible: the scene with every particle at its target point and every
    joint-tracked figure in its target pose (the rest as it moved), one ghost over the Motion's samples.
    An end effector's target is a point of the figure, not a pose of it: its keyframes are the handles."""
    figure = scene.loop.plant.figure
    names = list(figure.coordinates)
    t = np.asarray(motion.times)
    q = np.stack([np.asarray(motion.coordinates[c], dtype=float) for c in names], axis=1)
    objects = {o.name: o for o in spec.objects}
    placed = False
    for name, reference in refs.items():
        o = objects[name]
        if o.type == "particle":
            columns = [names.index(f"{name}.{axis}") for axis in "xyz"]
        elif o.controller == "cartesian":
            continue
        else:
            columns = [names.index(f"{name}.{c}") for c in o.model.coordinate_names()]
        q[:, columns] = np.asarray(reference(t)[0], dtype=float)
        placed = True
    return [figure_ghost("targets", "the targets", figure, q)] if placed else []

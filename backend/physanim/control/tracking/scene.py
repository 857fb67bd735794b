"""A tracking scene: objects merged into one plant, each wired to its controller and its target.

The compiled loop depends on the scene's structure only (which objects, models, controllers,
rules); targets, gains, spring constants and start states are numbers given per rollout, so a
moved keyframe or a new gain re-runs without building. See declaration.py for what a scene holds.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from physanim import cache
from physanim.control.closed_loop import ClosedLoop, LoopBuilder, ToActuators
from physanim.control.library import cartesian_servo, computed_torque, gravity_compensation, pd_servo
from physanim.control.objects import particle_model
from physanim.control.tracking.declaration import TrackingScenario
from physanim.dynamics import figure as figures
from physanim.models.merge import merge_models
from physanim.models.schema import Model
from physanim.simulation import ArticulatedPlant, PointSpring, Separation


def object_model(obj: Any, gravity: float) -> Model:
    if obj.type == "particle":
        return particle_model(mass=obj.mass, radius=obj.radius, max_force=obj.max_force, gravity=gravity)
    model = obj.model
    bodies = [b.model_copy(update={"joint": b.joint.model_copy(update={"position": tuple(
        np.add(b.joint.position, obj.origin))})}) if b.parent is None and b.joint.type not in ("planar", "free") else b
        for b in model.bodies]
    return model.model_copy(update={"bodies": bodies, "gravity": (0.0, gravity, 0.0)})


def _anchor(anchor: Any, objects: dict[str, Any]) -> tuple[str, tuple[float, float, float]]:
    body = "mass" if objects[anchor.object].type == "particle" else anchor.body
    return f"{anchor.object}.{body}", tuple(anchor.point)


@dataclass
class Scene:
    model: Model
    loop: ClosedLoop
    tracked: dict[str, str] = field(default_factory=dict)  # object -> units of its error ("m" or "rad")
    attachments: list[str] = field(default_factory=list)
    separation: bool = False


def _key(spec: TrackingScenario) -> str:
    objs = [{k: v for k, v in o.model_dump().items() if k in ("type", "name", "model", "mass", "max_force", "radius",
                                                               "controller", "gravity_compensation", "origin")}
            | {"ee": (o.end_effector.body, o.end_effector.point) if getattr(o, "end_effector", None) else None}
            for o in spec.objects]
    rules = [{"type": r.type, **({"a": r.a.model_dump(), "b": r.b.model_dump()} if r.type == "attach" else {})}
             for r in spec.coordination]
    return json.dumps([objs, rules, spec.gravity, spec.dt, spec.integrator], sort_keys=True, default=str)


def build_scene(spec: TrackingScenario) -> Scene:
    """The compiled loop of this scene's structure (built once per process)."""
    return cache.memo("control.scenes", _key(spec), lambda: _build(spec), size=8)


def _build(spec: TrackingScenario) -> Scene:
    objects = {o.name: o for o in spec.objects}
    parts = {o.name: object_model(o, spec.gravity) for o in spec.objects}
    model = merge_models(parts)
    forces, attachments = [], []
    for k, r in enumerate(spec.coordination):
        if r.type == "attach":
            forces.append(PointSpring(_anchor(r.a, objects), _anchor(r.b, objects), name=f"attach{k}"))
            attachments.append(f"attach{k}")
    particles = [o.name for o in spec.objects if o.type == "particle"]
    separation = any(r.type == "separation" for r in spec.coordination) and len(particles) > 1
    if separation:
        forces.append(Separation([(f"{p}.mass", (0.0, 0.0, 0.0)) for p in particles]))
    plant = ArticulatedPlant(figures.Figure.of(model), None, tuple(forces))
    builder = LoopBuilder(plant)
    names, actuators = model.coordinate_names(), [a.joint for a in model.actuators]
    scene = Scene(model, None, attachments=attachments, separation=separation)  # type: ignore[arg-type]
    for o in spec.objects:
        dofs = [i for i, n in enumerate(names) if n.startswith(f"{o.name}.")]
        drives = tuple(actuators.index(names[i]) for i in dofs) if o.type == "particle" or o.controller != "none" \
            else ()

        def q(s, dofs=dofs):  # noqa: ANN001, ANN202
            return ca.vertcat(*[s.q[i] for i in dofs])

        def v(s, dofs=dofs):  # noqa: ANN001, ANN202
            return ca.vertcat(*[s.v[i] for i in dofs])

        name = o.name
        if o.type == "particle" or o.controller in ("pd", "computed_torque"):
            n = len(dofs)
            builder.reference(name, n)
            if o.type == "figure" and o.controller == "computed_torque":
                ctrl, inputs = computed_torque(parts[name]), lambda s, q=q, v=v, r=name: {
                    "q": q(s), "v": v(s), "q_ref": s.references[r][0], "v_ref": s.references[r][1],
                    "a_ref": s.references[r][2]}
            else:
                ctrl, inputs = pd_servo(n, target_rate=True), lambda s, q=q, v=v, r=name: {
                    "q": q(s), "v": v(s), "q_target": s.references[r][0], "v_target": s.references[r][1]}
            builder.add(name, ctrl, inputs=inputs, output=ToActuators(drives))
            builder.output(f"error:{name}", 1, lambda s, q=q, r=name: ca.norm_2(s.references[r][0] - q(s)))
            scene.tracked[name] = "m" if o.type == "particle" else "rad"
        elif o.controller == "cartesian":
            ee = o.end_effector
            builder.reference(name, 3)
            builder.add(name, cartesian_servo(parts[name], ee.body, tuple(ee.point)), output=ToActuators(drives),
                        inputs=lambda s, q=q, v=v, r=name: {"q": q(s), "v": v(s), "x_target": s.references[r][0],
                                                            "v_target": s.references[r][1]})
            point = (f"{name}.{ee.body}", tuple(ee.point))
            builder.output(f"error:{name}", 1, lambda s, r=name, point=point: ca.norm_2(
                s.references[r][0] - s.plant.point(s.q, s.v, point)[0]))
            scene.tracked[name] = "m"
        if o.type == "figure" and o.controller in ("pd", "cartesian") and o.gravity_compensation:
            builder.add(f"{name}_gravity", gravity_compensation(parts[name]), inputs=lambda s, q=q: {"q": q(s)},
                        output=ToActuators(drives))
    for k, term in enumerate(t for t in forces if isinstance(t, PointSpring)):
        builder.output(f"stretch:{attachments[k]}", 1, lambda s, term=term: ca.norm_2(
            s.plant.point(s.q, s.v, term.a)[0] - s.plant.point(s.q, s.v, term.b)[0]))
    if separation:
        def closest(s):  # noqa: ANN001, ANN202
            ps = [s.plant.point(s.q, s.v, (f"{p}.mass", (0.0, 0.0, 0.0)))[0] for p in particles]
            return ca.mmin(ca.vertcat(*[ca.norm_2(ps[i] - ps[j]) for i in range(len(ps))
                                        for j in range(i + 1, len(ps))]))
        builder.output("min_separation", 1, closest)
    scene.loop = builder.build(dt=spec.dt, integrator=spec.integrator)
    return scene

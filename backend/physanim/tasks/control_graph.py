"""The `control_graph` task: a figure driven by a state machine of control laws (Hodgins et al. 1995's
"different control laws ... according to the current state"), simulated from an initial state.

The graph (control/graph/) is written as data or named as a preset ("raibert_hopper",
"simbicon_walk", "biped_run"), with `parameters` overriding its numbers by name; it compiles with the dynamics
into one step function rolled out in C (compile.py). Pushes are forces on a body over a time window.

The Motion: coordinates, actuator forces, contact forces (contact:<point>:normal|tangent_x), body
poses; the graph (states, edges), the active state per sample and every transition taken in
Motion.graph; in solver_state the flat parameter vector by name, {"parameters": {name: value}}.
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from physanim import dynamics as D
from physanim.control.graph.compile import GraphRollout, Push, build_step, cached_rollout, parameter_table
from physanim.control.graph.presets import INITIAL_STATES, PRESETS, preset
from physanim.control.graph.schema import Graph, model_names, naming
from physanim.models import GroundContact, Model, list_models, load_model
from physanim.motion import GraphEdge, GraphSwitch, GraphTrace, Motion, contact_series
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks._dynamics_common import (
    ModelRef,
    articulated_motion,
    checked_initial_state,
    configuration,
    recorded,
    step_report,
    velocity,
)
from physanim.tasks._rollout import drive_segments
from physanim.tasks.base import DurationLimit, SpecBase, dt_within_step_limit, step_count

SEGMENT_STEPS = 4096  # steps between progress reports and stop checks


class PushSpec(BaseModel):
    """An external force on a body's centre of mass, world frame, during [start, start + duration)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    body: str = Field(description="a body of the model, e.g. 'torso'")
    force: tuple[float, float, float] = Field(description="[fx, fy, fz] (N), world frame, y up")
    start: float = Field(ge=0.0, description="s")
    duration: float = Field(gt=0.0, le=10.0, description="s")


def _graph_input(value: Any) -> Any:
    return preset(value) if isinstance(value, str) else value


class ControlGraphSpec(SpecBase):
    """Simulate a figure under a control graph: states with PD, attitude, thrust and foot-placement laws."""

    # the studio opens a kind on its schema's first example (a spec the server accepts as it is)
    model_config = ConfigDict(json_schema_extra={"examples": [
        {"kind": "control_graph", "graph": "raibert_hopper", "parameters": {"speed": 0.5},
                  "q0": {"base_y": 0.8}, "duration": 5.0}]})

    kind: Literal["control_graph"]
    model: ModelRef = Field(default="raibert_hopper", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline; "
                                        "default: the preset's model when `graph` names a preset")
    graph: Graph = Field(description=f"the graph inline, or a preset's name: {', '.join(PRESETS)}")
    parameters: dict[str, float] = Field(default_factory=dict, description="override graph numbers by name "
                                         "(see solver_state.parameters of a result for all the names)")
    initial_state: str | None = Field(default=None, description="the state at t = 0; default the graph's initial")
    q0: dict[str, float] | list[float] | None = Field(default=None, description="initial coordinates (m, rad); "
                                                      "default the preset's own (biped_run), else neutral")
    v0: dict[str, float] | list[float] | None = Field(default=None, description="initial velocities (m/s, rad/s); "
                                                      "default the preset's own (biped_run), else zero")
    pushes: list[PushSpec] = Field(default_factory=list, max_length=16)
    duration: DurationLimit = Field(default=5.0, gt=0, description="simulated time (s)")
    dt: float = Field(default=0.001, ge=1e-5, le=0.01, description="time step (s)")
    integrator: Literal["rk4", "euler"] = "rk4"
    ground: GroundContact | None = Field(default=None, description="ground contact; default the model's own")
    output_every: int | None = Field(default=None, ge=1, le=1_000_000, description="keep every k-th step in the "
                                     "Motion (and the last); default: at most 2001 samples")

    @model_validator(mode="wrap")
    @classmethod
    def _names_of_model(cls, data: Any, handler: Any) -> ControlGraphSpec:
        """The graph's expressions are checked against the model's names while the fields are validated."""
        if isinstance(data, dict) and isinstance(data.get("graph"), str) and data["graph"] in PRESETS:
            name, own = data["graph"], PRESETS[data["graph"]][0]  # its model by default
            # and its initial state (q0, v0) if it has one, written for its own model's coordinates
            own_state = INITIAL_STATES.get(name, {}) if data.get("model", own) == own else {}
            initial = {field: dict(values) for field, values in own_state.items()}  # copies: specs never share
            data = {"model": own, **initial, **data, "graph": preset(name)}
        model = _model_of(data.get("model", "raibert_hopper")) if isinstance(data, dict) else None
        with naming(**(model_names(model).__dict__ if model is not None else {})):
            return handler(data)

    @field_validator("graph", mode="before")
    @classmethod
    def _preset(cls, value: Any) -> Any:
        return _graph_input(value)

    @field_validator("parameters")
    @classmethod
    def _known_parameters(cls, parameters: dict[str, float], info: ValidationInfo) -> dict[str, float]:
        graph = info.data.get("graph")
        if graph is not None:
            known = list(parameter_table(graph))
            unknown = [n for n in parameters if n not in known]
            if unknown:
                raise ValueError(f"{', '.join(map(repr, unknown))} not a parameter of this graph; known: "
                                 f"{', '.join(known)}")
        return parameters

    @field_validator("initial_state")
    @classmethod
    def _known_state(cls, name: str | None, info: ValidationInfo) -> str | None:
        graph = info.data.get("graph")
        if name is not None and graph is not None and name not in [s.name for s in graph.states]:
            raise ValueError(f"{name!r} is not a state of the graph; known: {', '.join(s.name for s in graph.states)}")
        return name

    _initial_state = field_validator("q0", "v0")(checked_initial_state)

    @field_validator("pushes")
    @classmethod
    def _bodies(cls, pushes: list[PushSpec], info: ValidationInfo) -> list[PushSpec]:
        if (model := info.data.get("model")) is not None:
            bodies = [b.name for b in model.bodies]
            for k, p in enumerate(pushes):
                if p.body not in bodies:
                    raise ValueError(f"push {k}: {p.body!r} is not a body of this model; known: {', '.join(bodies)}")
        return pushes

    _steps_within_limit = field_validator("dt")(dt_within_step_limit)


def _model_of(value: Any) -> Model | None:
    try:
        if isinstance(value, str):
            return load_model(value) if value in list_models() else None
        return Model.model_validate(value)
    except ValueError:
        return None


def structure_key(spec: ControlGraphSpec) -> str:
    """What the compiled step depends on: everything but the parameters' values."""
    graph = spec.graph.model_copy(update={"parameters": dict.fromkeys(spec.graph.parameters, 0.0)})
    ground = spec.ground or spec.model.ground
    return "|".join([D.articulation(spec.model).key, graph.model_dump_json(), f"{spec.dt!r}", spec.integrator,
                     ground.model_dump_json(), ",".join(p.body for p in spec.pushes)])


def pushes(spec: ControlGraphSpec) -> list[Push]:
    return [Push(p.body, tuple(p.force), p.start, p.duration) for p in spec.pushes]


def rollout_for(spec: ControlGraphSpec) -> GraphRollout:
    """The compiled rollout of this spec's structure (built once per process)."""
    ground = spec.ground or spec.model.ground
    return cached_rollout(structure_key(spec), lambda: build_step(spec.model, spec.graph, dt=spec.dt,
                                                                  integrator=spec.integrator, ground=ground,
                                                                  pushes=pushes(spec)))


def parameter_vector(spec: ControlGraphSpec) -> tuple[list[str], np.ndarray]:
    """The flat parameter vector (names, values) with the spec's overrides."""
    table = parameter_table(spec.graph, pushes(spec)) | spec.parameters
    return list(table), np.array(list(table.values()), dtype=float)


def initial_state(spec: ControlGraphSpec) -> np.ndarray:
    """z0 = [q0; v0; state index; 0; 0; memories' initial values]."""
    graph = spec.graph
    first = spec.initial_state or graph.initial or graph.states[0].name
    q0, v0 = configuration(spec.model, spec.q0), velocity(spec.model, spec.v0)
    return np.concatenate([q0, v0, [graph.state_index(first), 0.0, 0.0], list(graph.memory.values())])


def prepare(spec: ControlGraphSpec) -> None:
    rollout_for(spec)


def run(spec: ControlGraphSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
        parameters: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, str, str]:
    """Every step: states (n + 1, nz) from z0, outputs (n, ny), status and message. `parameters`: a whole
    flat vector in the order of parameter_vector (what `tune` varies), default the spec's."""
    rollout = rollout_for(spec)
    p = parameter_vector(spec)[1] if parameters is None else np.asarray(parameters, dtype=float)
    n = step_count(spec.duration, spec.dt)
    Z, Y = np.empty((n + 1, rollout.step.nz)), np.empty((n, rollout.ny))
    Z[0] = initial_state(spec)

    def advance(done: int, stop: int) -> np.ndarray:
        Z[done + 1:stop + 1], Y[done:stop] = rollout(Z[done], p, stop - done)
        return Z[done + 1:stop + 1]

    done, status, message = drive_segments(n, SEGMENT_STEPS, advance, t0=0.0, dt=spec.dt, report=report,
                                           should_stop=should_stop)
    return Z[:done + 1], Y[:done], status, message


def state_record(spec: ControlGraphSpec, Z: np.ndarray, keep: np.ndarray) -> GraphTrace:
    """The graph and the state sequence: the index per kept sample, and every transition taken."""
    mode = np.rint(Z[:, spec.model.nq + spec.model.nv]).astype(int)
    names = [s.name for s in spec.graph.states]
    changes = np.flatnonzero(mode[1:] != mode[:-1])
    # z[k+1] holds the state the step from z[k] switched to, at the step's start time k dt
    switches = [GraphSwitch(time=round(float(k * spec.dt), 9), source=names[mode[k]], target=names[mode[k + 1]])
                for k in changes]
    edges = [GraphEdge(source=state.name, target=t.to, condition=str(t.condition))
             for state in spec.graph.states for t in state.transitions]
    return GraphTrace(states=names, edges=edges, state_index=mode[keep].tolist(), switches=switches)


def solve(spec: ControlGraphSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: dict[str, Any] | None = None) -> Motion:
    started = time.perf_counter()
    model = spec.model
    rollout = rollout_for(spec)
    setup = time.perf_counter() - started
    Z, Y, status, message = run(spec, report=report, should_stop=should_stop)
    steps, nq, nu = len(Z) - 1, model.nq, model.nu
    keep = recorded(steps, spec.output_every)
    rows = np.minimum(keep, max(steps - 1, 0))  # the last sample shows the last step's forces
    nc = rollout.step.n_contacts
    U = Y[rows, :nu] if steps else np.zeros((len(keep), nu))
    F = Y[rows, nu:nu + 3 * nc].reshape(len(keep), nc, 3, order="C") if steps else np.zeros((len(keep), nc, 3))
    names = D.articulation(model).contacts
    series: dict[str, np.ndarray] = {a.name: U[:, k] * a.gear for k, a in enumerate(model.actuators)}
    series |= contact_series([c.name for c in names][:nc], F, model.planar)
    record = state_record(spec, Z, keep)
    times = keep * spec.dt
    solver = step_report(f"control-graph-{spec.integrator}", status, steps, time.perf_counter() - started, message)
    solver.setup_s = setup
    normal = F[:, :, 1]
    validity = {"max_contact_normal_N": float(normal.max()) if normal.size else 0.0,
                "transitions": float(len(record.switches))}
    motion = articulated_motion("control_graph", model, times, Z[keep, :nq], series, solver, validity)
    pnames, pvalues = parameter_vector(spec)
    motion.graph = record
    motion.solver_state = {"parameters": dict(zip(pnames, pvalues.tolist(), strict=True))}
    return motion


Spec = ControlGraphSpec

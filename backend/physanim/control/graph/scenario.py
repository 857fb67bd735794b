"""A control graph run, declared: a figure, its graph, the start, pushes, and how long; and running it.

The graph is written as data or named as a preset ("raibert_hopper", "simbicon_walk", "biped_run"),
with `parameters` overriding its numbers by name. It compiles with the dynamics into one Step
(compile.py), rolled out in C by the simulation driver. Every number of the graph (and of the
pushes) is an entry of one named parameter vector, so a run with other numbers (a tuning
candidate, an edited gain) is a new rollout, never a new build.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from physanim.control.graph.compile import Push, build_step, parameter_table
from physanim.control.graph.presets import INITIAL_STATES, PRESETS, preset
from physanim.control.graph.schema import Graph, model_names, naming
from physanim.dynamics.figure import Figure
from physanim.limits import DurationLimit, dt_within_step_limit
from physanim.models import GroundContact, Model, list_models, load_model
from physanim.models.checks import FieldErrors
from physanim.models.fields import COORDINATES, VELOCITIES, ModelRef, checked_initial_state, configuration, velocity
from physanim.models.library import stored_model
from physanim.motion import GraphEdge, GraphSwitch, GraphTrace, Handle, Motion, SolverReport
from physanim.motion.build import articulated_motion, contact_series, recorded
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.simulation import ArticulatedPlant, Rollout, Run, cached_rollout, drive
from physanim.simulation.validity import inside_floor

SEGMENT_STEPS = 4096  # steps between progress reports and stop checks


class PushSpec(BaseModel):
    """An external force on a body's centre of mass, world frame, during [start, start + duration)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    body: str = Field(description="a body of the model, e.g. 'torso'")
    force: tuple[float, float, float] = Field(description="[fx, fy, fz] (N), world frame, y up")
    start: float = Field(ge=0.0, description="s")
    duration: float = Field(gt=0.0, le=10.0, description="s")


def _model_of(value: Any) -> Model | None:
    try:
        if isinstance(value, str):
            return load_model(value) if value in list_models() else stored_model(value)  # an imported one
        return Model.model_validate(value)
    except ValueError:
        return None


class GraphScenario(BaseModel):
    """A figure under a control graph: states with PD, attitude, thrust and foot-placement laws."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    model: ModelRef = Field(default="raibert_hopper", validate_default=True,
                            description="a built-in model's name (GET /api/models) or a whole model inline; "
                                        "default: the preset's model when `graph` names a preset")
    graph: Graph = Field(description=f"the graph inline, or a preset's name: {', '.join(PRESETS)}")
    parameters: dict[str, float] = Field(default_factory=dict, description="override graph numbers by name "
                                         "(see solver_state.parameters of a result for all the names)")
    initial_state: str | None = Field(default=None, description="the state at t = 0; default the graph's initial")
    q0: dict[str, float] | list[float] | None = Field(default=None, json_schema_extra=COORDINATES,
                                                      description="initial coordinates (m, rad); "
                                                      "default the preset's own (biped_run), else neutral")
    v0: dict[str, float] | list[float] | None = Field(default=None, json_schema_extra=VELOCITIES,
                                                      description="initial velocities (m/s, rad/s); "
                                                      "default the preset's own (biped_run), else zero")
    pushes: list[PushSpec] = Field(default_factory=list, max_length=16)
    duration: DurationLimit = Field(default=5.0, gt=0, description="simulated time (s)")
    dt: float = Field(default=0.001, ge=1e-5, le=0.01, description="time step (s)")
    integrator: Literal["rk4", "euler"] = "rk4"
    ground: GroundContact | None = Field(default=None, description="ground contact; default the model's own")

    @model_validator(mode="wrap")
    @classmethod
    def _names_of_model(cls, data: Any, handler: Any) -> Any:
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
        return preset(value) if isinstance(value, str) else value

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

    @model_validator(mode="after")
    def _on_the_floor(self) -> GraphScenario:
        said = inside_floor(Figure.of(self.model), configuration(self.model, self.q0))
        if said is not None:
            errors = FieldErrors()
            errors.add(("q0",), self.q0, "inside_floor", said)
            errors.raise_if_any(type(self).__name__)
        return self

    @property
    def steps(self) -> int:
        return max(1, int(round(self.duration / self.dt)))


# --- running it ----------------------------------------------------------------------------------


def plant_of(scenario: GraphScenario) -> ArticulatedPlant:
    return ArticulatedPlant(Figure.of(scenario.model), scenario.ground or scenario.model.ground)


def pushes(scenario: GraphScenario) -> list[Push]:
    return [Push(p.body, tuple(p.force), p.start, p.duration) for p in scenario.pushes]


def rollout_of(scenario: GraphScenario, plant: ArticulatedPlant | None = None) -> Rollout:
    """The compiled rollout of this scenario's structure (everything but the numbers), built once per process."""
    plant = plant or plant_of(scenario)
    graph = scenario.graph.model_copy(update={"parameters": dict.fromkeys(scenario.graph.parameters, 0.0)})
    key = ("control_graph", plant.key, graph.model_dump_json(), scenario.dt, scenario.integrator,
           tuple(p.body for p in scenario.pushes))
    return cached_rollout(key, lambda: build_step(plant, scenario.graph, dt=scenario.dt,
                                                  integrator=scenario.integrator, pushes=pushes(scenario)))


def parameter_vector(scenario: GraphScenario) -> tuple[list[str], np.ndarray]:
    """The flat parameter vector (names, values) with the scenario's overrides."""
    table = parameter_table(scenario.graph, pushes(scenario)) | scenario.parameters
    return list(table), np.array(list(table.values()), dtype=float)


def initial_state(scenario: GraphScenario) -> np.ndarray:
    """z0 = [q0; v0; state index; 0; 0; memories' initial values]."""
    graph = scenario.graph
    first = scenario.initial_state or graph.initial or graph.states[0].name
    q0, v0 = configuration(scenario.model, scenario.q0), velocity(scenario.model, scenario.v0)
    return np.concatenate([q0, v0, [graph.state_index(first), 0.0, 0.0], list(graph.memory.values())])


def run(scenario: GraphScenario, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
        parameters: np.ndarray | None = None) -> Run:
    """Every step from z0: states (n + 1, nz), outputs (n, ny), status and message. `parameters`: a whole flat
    vector in the order of parameter_vector (what tuning varies), default the scenario's."""
    p = parameter_vector(scenario)[1] if parameters is None else np.asarray(parameters, dtype=float)
    return drive(rollout_of(scenario), initial_state(scenario), p, n=scenario.steps, dt=scenario.dt, report=report,
                 should_stop=should_stop, segment=SEGMENT_STEPS)


def state_record(scenario: GraphScenario, Z: np.ndarray, keep: np.ndarray) -> GraphTrace:
    """The graph and the state sequence: the index per kept sample, and every transition taken."""
    mode = np.rint(Z[:, scenario.model.nq + scenario.model.nv]).astype(int)
    names = [s.name for s in scenario.graph.states]
    changes = np.flatnonzero(mode[1:] != mode[:-1])
    # z[k+1] holds the state the step from z[k] switched to, at the step's start time k dt
    switches = [GraphSwitch(time=round(float(k * scenario.dt), 9), source=names[mode[k]], target=names[mode[k + 1]])
                for k in changes]
    edges = [GraphEdge(source=state.name, target=t.to, condition=str(t.condition))
             for state in scenario.graph.states for t in state.transitions]
    return GraphTrace(states=names, edges=edges, state_index=mode[keep].tolist(), switches=switches)


def graph_motion(scenario: GraphScenario, run: Run, *, kind: str, every: int | None, solver: SolverReport,
                 series: Mapping[str, np.ndarray] | None = None, validity: Mapping[str, float] | None = None,
                 handles: list[Handle] | None = None,
                 extra_bodies: Mapping[str, tuple[Any, Any]] | None = None) -> Motion:
    """The Motion of a run: coordinates, actuator forces, contact forces, body poses; the graph, its active
    state per sample and every transition taken; in solver_state the parameter vector by name. `series`:
    more plots, one value per state of the run (steps + 1, e.g. a supervisor's commands); `validity`: more
    figures beside the graph's own; `extra_bodies`: still scene bodies (articulated_motion's)."""
    figure, step = Figure.of(scenario.model), rollout_of(scenario).step
    keep = recorded(run.steps, every)
    rows = np.minimum(keep, max(run.steps - 1, 0))  # the last sample shows the last step's forces
    Y = run.y[rows] if run.steps else np.zeros((len(keep), step.ny))
    contacts = plant_of(scenario).contacts
    F = Y[:, step.y["contact_force"]].reshape(len(keep), len(contacts), 3)
    forces = {name: u * d.gear for name, u, d in zip(figure.actuators, Y[:, step.y["controls"]].T, figure.drives,
                                                     strict=True)}
    forces |= contact_series(contacts, F, figure.planar)
    record = state_record(scenario, run.x, keep)
    forces |= {name: np.asarray(values)[keep] for name, values in (series or {}).items()}
    figures = {"max_contact_normal_N": float(F[:, :, 1].max()) if F.size else 0.0,
               "transitions": float(len(record.switches)), **(validity or {})}
    names, values = parameter_vector(scenario)
    return articulated_motion(kind, figure, keep * scenario.dt, run.x[keep, :figure.nq], forces, solver, figures,
                              handles=handles, graph=record, extra_bodies=extra_bodies,
                              solver_state={"parameters": dict(zip(names, values.tolist(), strict=True))})

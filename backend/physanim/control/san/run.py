"""A network on its creature: the compiled rollout (once per shape), one trial, how far it went and whether it
fell, its gait (per foot: touchdowns per second and duty factor), and its Motion.

A trial's score is the distance its `forward` coordinate travelled; a creature that falls is scored at
the moment it fell, less a body length. Trials are deterministic: the same network gives the same
motion to the last bit, in any process.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, PlainSerializer, field_validator

from physanim.control.san.compile import build_step
from physanim.control.san.creature import SanCreature
from physanim.control.san.creatures import CREATURES, creature_data
from physanim.control.san.network import Layout, Network, node_names
from physanim.dynamics.figure import Figure
from physanim.limits import DurationLimit, dt_within_step_limit
from physanim.models.fields import configuration
from physanim.motion import Motion, NetworkEdge, NetworkNode, NetworkTrace, SolverReport
from physanim.motion.build import articulated_motion, contact_series, recorded
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.simulation import ArticulatedPlant, Rollout, Run, cached_rollout, drive
from physanim.simulation.validity import max_penetration

FALL_PENALTY = 1.0  # body lengths taken off the distance of a creature that fell
BLOWN_UP = -1e9  # the score of a trial whose simulation blew up (finite, so that it stays JSON)
SEGMENT = 5000  # steps between progress reports and stop checks
AIRBORNE_S = 0.02  # off the ground at least this long before a contact counts as a touchdown


def _creature_input(value: Any) -> Any:
    return creature_data(value) if isinstance(value, str) else value


def _creature_as_given(creature: SanCreature) -> Any:
    """A built-in creature left as it is is stored by its name."""
    for name in CREATURES:
        if creature.model_dump(mode="json") == SanCreature.model_validate(creature_data(name)).model_dump(mode="json"):
            return name
    return creature.model_dump(mode="json")


CreatureRef = Annotated[SanCreature, BeforeValidator(_creature_input, json_schema_input_type=str | SanCreature),
                        PlainSerializer(_creature_as_given, return_type=str | dict)]


class SanTrial(BaseModel):
    """A creature, how long a trial lasts, and how it is simulated."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    creature: CreatureRef = Field(description=f"a built-in creature ({', '.join(CREATURES)}) or one inline")
    duration: DurationLimit = Field(default=20.0, gt=0.0, description="simulated time of a trial (s)")
    dt: float = Field(default=1e-3, ge=1e-4, le=5e-3, description="simulation step, also the network's (s)")
    integrator: Literal["rk4", "euler"] = Field(
        default="rk4", description="RK4, or semi-implicit Euler (stable on these light creatures at half the step)")

    _steps_within_limit = field_validator("dt")(dt_within_step_limit)

    @property
    def steps(self) -> int:
        return max(1, int(round(self.duration / self.dt)))


def plant_of(trial: SanTrial) -> ArticulatedPlant:
    model = trial.creature.model
    return ArticulatedPlant(Figure.of(model), trial.creature.ground or model.ground)


def layout_of(trial: SanTrial, hidden: int) -> Layout:
    return Layout(len(trial.creature.sensors), hidden, len(trial.creature.servos))


def rollout_of(trial: SanTrial, hidden: int) -> Rollout:
    """The compiled rollout of this creature with networks of `hidden` hidden nodes (their numbers are inputs)."""
    plant, c = plant_of(trial), trial.creature
    structure = c.model_dump(mode="json", include={"sensors", "servos"})
    key = ("san", plant.key, repr(structure), hidden, trial.dt, trial.integrator)
    return cached_rollout(key, lambda: build_step(c, plant, hidden, dt=trial.dt, integrator=trial.integrator))


def initial_state(trial: SanTrial, hidden: int) -> np.ndarray:
    """The creature at rest in its q0, every node 0 (switches open, timers at 0)."""
    figure = Figure.of(trial.creature.model)
    rows = hidden + len(trial.creature.servos)
    return np.concatenate([configuration(trial.creature.model, trial.creature.q0), np.zeros(figure.nv),
                           np.zeros(3 * rows)])


def trial_run(trial: SanTrial, network: Network, *, report: ReportFn = no_report,
              should_stop: StopFn = never_stop) -> Run:
    """One trial of the network: every state and output of every step."""
    layout = layout_of(trial, network.hidden)
    return drive(rollout_of(trial, network.hidden), initial_state(trial, network.hidden), layout.pack(network),
                 n=trial.steps, dt=trial.dt, report=report, should_stop=should_stop, segment=SEGMENT)


@dataclass
class Outcome:
    distance_m: float  # travel of `forward` until the end, or until the fall
    fell: bool
    fall_time_s: float | None
    score: float  # distance, less FALL_PENALTY body lengths after a fall (BLOWN_UP for a simulation that blew up)
    body_lengths: float


def fall_index(trial: SanTrial, x: np.ndarray) -> int | None:
    """The first sample at which the creature counts as fallen (x: states), or None."""
    names = trial.creature.model.coordinate_names()
    fallen = np.zeros(len(x), dtype=bool)
    for f in trial.creature.fall:
        value = x[:, names.index(f.coordinate)]
        fallen |= value < f.below if f.below is not None else np.abs(value) > f.beyond
    return int(np.argmax(fallen)) if fallen.any() else None


def outcome(trial: SanTrial, run: Run) -> Outcome:
    if run.status == "failed" or not np.isfinite(run.x).all():
        return Outcome(0.0, True, None, BLOWN_UP, 0.0)
    forward = trial.creature.model.coordinate_names().index(trial.creature.forward)
    end = fall_index(trial, run.x)
    last = len(run.x) - 1 if end is None else end
    distance = float(run.x[last, forward] - run.x[0, forward])
    length = trial.creature.body_length
    score = distance - (FALL_PENALTY * length if end is not None else 0.0)
    return Outcome(distance, end is not None, None if end is None else end * trial.dt, score, distance / length)


def gait(trial: SanTrial, run: Run, hidden: int) -> dict[str, dict[str, float]]:
    """Per contact sensor, over the second half of the trial (after the start-up): touchdowns per second (a
    touchdown after at least AIRBORNE_S off the ground: a foot bouncing on the compliant floor is one
    contact) and the duty factor (the fraction of the time in contact)."""
    sensors = run.y[:, rollout_of(trial, hidden).step.y["sensors"]]
    half = sensors[len(sensors) // 2:] > 0.5
    span = max(len(half) * trial.dt, trial.dt)
    gap = max(1, int(round(AIRBORNE_S / trial.dt)))
    out = {}
    for k, s in enumerate(trial.creature.sensors):
        if s.type == "contact" and len(half):
            on = half[:, k]
            rises = np.flatnonzero(on[1:] & ~on[:-1]) + 1
            falls = np.flatnonzero(~on[1:] & on[:-1]) + 1
            airborne = [r for r in rises if len(falls[falls < r]) and r - falls[falls < r][-1] >= gap]
            out[s.name] = {"touchdowns_per_s": len(airborne) / span, "duty_factor": float(np.mean(on))}
    return out


def said(result: Outcome, duration: float) -> str:
    """A trial's outcome in words (a solver's return status says it)."""
    lengths = f"{result.body_lengths:.2f} body lengths"
    if not result.fell:
        return f"travelled {result.distance_m:.3f} m ({lengths}) in {duration:g} s"
    if result.fall_time_s is None:
        return "the simulation blew up"
    return f"fell at {result.fall_time_s:.2f} s, after {result.distance_m:.3f} m ({lengths})"


def trial_record(trial: SanTrial, network: Network, run: Run) -> tuple[dict[str, Any], dict[str, float], str]:
    """What a Motion of a trial reports: its solver_state (the network, named; the outcome; the gait), its
    validity (distance, body lengths, fall, deepest penetration of the floor) and its outcome in words."""
    result = outcome(trial, run)
    state: dict[str, Any] = {
        "network": named(trial, network).model_dump(mode="json"),
        "outcome": {"distance_m": result.distance_m, "body_lengths": result.body_lengths, "fell": result.fell,
                    "fall_time_s": result.fall_time_s, "score": result.score,
                    "body_length_m": trial.creature.body_length},
        "gait": gait(trial, run, network.hidden)}
    figure = Figure.of(trial.creature.model)
    validity = {"distance_m": result.distance_m, "body_lengths": result.body_lengths, "fell": float(result.fell),
                "max_penetration_m": max_penetration(figure, run.x[:, :figure.nq])}
    return state, validity, said(result, trial.duration)


def named(trial: SanTrial, network: Network) -> Network:
    """The network with its nodes' names stated (as a found network is stored)."""
    c = trial.creature
    return network.model_copy(update={"nodes": node_names(c.sensor_names, network.hidden, c.servo_names)})


def trace(trial: SanTrial, network: Network, run: Run, keep: np.ndarray) -> NetworkTrace:
    """The network as the page draws it, and every node's output at the kept samples."""
    c = trial.creature
    names = node_names(c.sensor_names, network.hidden, c.servo_names)
    kinds = ["sensor"] * len(c.sensors) + ["hidden"] * network.hidden + ["actuator"] * len(c.servos)
    nodes = [NetworkNode(name=n, kind=k) for n, k in zip(names, kinds, strict=True)]
    edges = [NetworkEdge(source=names[j], target=names[len(c.sensors) + i], weight=w)
             for i, row in enumerate(network.weights) for j, w in enumerate(row) if w != 0.0]
    y = rollout_of(trial, network.hidden).step.y
    rows = np.minimum(keep, max(run.steps - 1, 0))  # the last sample shows the last step's outputs
    values = np.hstack([run.y[rows][:, y["sensors"]], run.y[rows][:, y["nodes"]]]) if run.steps else \
        np.zeros((len(keep), len(names)))
    return NetworkTrace(nodes=nodes, edges=edges, activity=np.rint(values).astype(int).T.tolist(),
                        hidden=network.hidden, weights=network.weights, thresholds=network.thresholds,
                        delays=network.delays, hysteresis=network.hysteresis)


def san_motion(trial: SanTrial, network: Network, run: Run, *, kind: str, solver: SolverReport,
               every: int | None = None, validity: dict[str, float] | None = None,
               solver_state: dict[str, Any] | None = None) -> Motion:
    """The Motion of a trial: coordinates, actuator forces, contact forces, poses, and the network's activity."""
    figure, step = Figure.of(trial.creature.model), rollout_of(trial, network.hidden).step
    keep = recorded(run.steps, every)
    rows = np.minimum(keep, max(run.steps - 1, 0))
    Y = run.y[rows] if run.steps else np.zeros((len(keep), step.ny))
    contacts = plant_of(trial).contacts
    series = {name: u * d.gear for name, u, d in zip(figure.actuators, Y[:, step.y["controls"]].T, figure.drives,
                                                     strict=True)}
    series |= contact_series(contacts, Y[:, step.y["contact_force"]].reshape(len(keep), len(contacts), 3),
                             figure.planar)
    motion = articulated_motion(kind, figure, keep * trial.dt, run.x[keep, :figure.nq], series, solver, validity,
                                solver_state=solver_state)
    motion.network = trace(trial, network, run, keep)
    return motion

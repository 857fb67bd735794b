"""Skills sequenced: a supervisor decides every `decision_interval` which of a creature's learned gaits runs
next, from a script of commands or from what the creature senses, and the compiled closed loop runs it.

Skills are move_forward(velocity) and turn(velocity, angle) (skills.py): gaits tuned at grid
velocities and interpolated. A change of gait changes parameters only, and the oscillator's phase
carries over, so the motion never jumps.
- a script: commands in order: move_forward for a duration, turn until the heading has turned by
  the angle (or a timeout), rest (a straight body);
- seek: sensors in the loop: the bearing of the target from the creature's heading; turn towards
  it while it is off by more than `turn_when`, swim straight otherwise, rest on arrival.
"""

from __future__ import annotations

import time
from typing import Annotated, Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from physanim.control.creatures import Fluid, GaitLoop, OscillatorSpec, cached_gait_loop
from physanim.control.objectives import forward_speed
from physanim.control.recording import full_trajectory, motion_from_rollout
from physanim.control.skills import SkillTable
from physanim.models.components import components
from physanim.motion import Handle, Motion, SolverReport
from physanim.progress import Progress, ReportFn, StopFn, never_stop, no_report

PlanePoint = components("xy")

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
Speed = Annotated[float, Field(gt=0.0, le=5.0, description="m/s")]


class MoveForward(BaseModel):
    model_config = _STRICT
    command: Literal["move_forward"]
    velocity: Speed
    duration: float = Field(gt=0.0, le=600.0, description="s")


class Turn(BaseModel):
    model_config = _STRICT
    command: Literal["turn"]
    velocity: Speed
    angle: float = Field(ge=-50.0, le=50.0, description="heading change (rad), positive = to the left")
    timeout: float = Field(default=30.0, gt=0.0, le=600.0, description="give up after this long (s)")


class Rest(BaseModel):
    model_config = _STRICT
    command: Literal["rest"]
    duration: float = Field(gt=0.0, le=600.0, description="s")


Command = Annotated[MoveForward | Turn | Rest, Field(discriminator="command")]


class Seek(BaseModel):
    model_config = _STRICT
    target: PlanePoint = Field(description="point in the x-y plane to swim to (m)")
    velocity: Speed = 0.15
    turn_when: float = Field(default=0.35, gt=0.0, le=3.2, description="turn while the bearing is off by more (rad)")
    arrive_radius: float = Field(default=0.15, gt=0.0, le=10.0, description="arrived within this distance (m)")


class Supervised(Protocol):
    """What the supervisor runs: a creature, its behaviour (a script or a seek) and the simulation's step."""

    creature: str
    script: list[MoveForward | Turn | Rest] | None
    seek: Seek | None
    duration: float
    dt: float
    integrator: Literal["rk4", "euler"]
    decision_interval: float
    fluid: Fluid


def check_velocities(table: SkillTable, commands: list, seek: Seek | None) -> None:
    velocities = [(c.command, c.velocity) for c in commands if not isinstance(c, Rest)]
    if seek is not None:
        velocities += [("move_forward", seek.velocity), ("turn", seek.velocity)]
    for skill, v in velocities:
        low, high = table.velocity_range(skill)
        if not low - 1e-9 <= v <= high + 1e-9:
            raise ValueError(f"{skill} velocity {v} m/s is outside the range the skill was learned for, "
                             f"[{low}, {high}] m/s")


REST = OscillatorSpec(amplitude=0.0)
ARRIVED_REST_S = 2.0  # the motion ends this long after arriving


class Supervisor:
    """Chooses the gait for the next interval from the script or the sensors; logs what it chose."""

    def __init__(self, spec: Supervised, table: SkillTable):
        self.spec, self.table = spec, table
        self.index, self.started, self.heading0 = 0, 0.0, None
        self.arrived_at: float | None = None
        self.log: list[tuple[float, str, float]] = []  # (time, command, velocity)

    def decide(self, t: float, com: np.ndarray, heading: float) -> tuple[OscillatorSpec, str, float] | None:
        """The gait, command name and commanded velocity for [t, t + interval), or None when done."""
        if self.spec.seek is not None:
            return self._seek(t, com, heading)
        while self.index < len(self.spec.script or []):
            c = self.spec.script[self.index]  # type: ignore[index]
            if self.heading0 is None:
                self.started, self.heading0 = t, heading
            if isinstance(c, Turn):
                turned = (heading - self.heading0) * np.sign(c.angle)
                if turned < abs(c.angle) and t - self.started < c.timeout:
                    gait, _ = self.table.turning(c.velocity, np.sign(c.angle))
                    return gait, "turn_left" if c.angle > 0 else "turn_right", c.velocity
            elif t - self.started < c.duration - 1e-9:
                if isinstance(c, Rest):
                    return REST, "rest", 0.0
                return self.table.forward(c.velocity), "move_forward", c.velocity
            self.index, self.heading0 = self.index + 1, None
        return None

    def _seek(self, t: float, com: np.ndarray, heading: float) -> tuple[OscillatorSpec, str, float] | None:
        seek = self.spec.seek
        assert seek is not None
        offset = np.asarray(seek.target) - com[:2]
        if self.arrived_at is not None or np.linalg.norm(offset) < seek.arrive_radius:
            self.arrived_at = t if self.arrived_at is None else self.arrived_at
            return None if t >= self.arrived_at + ARRIVED_REST_S else (REST, "rest", 0.0)
        bearing = float(np.angle(np.exp(1j * (np.arctan2(offset[1], offset[0]) - heading))))
        if abs(bearing) > seek.turn_when:  # the target is to the left (bearing > 0) or to the right
            gait, _ = self.table.turning(seek.velocity, np.sign(bearing))
            return gait, "turn_left" if bearing > 0 else "turn_right", seek.velocity
        return self.table.forward(seek.velocity), "move_forward", seek.velocity


COMMAND_CODE = {"rest": 0.0, "move_forward": 1.0, "turn_left": 2.0, "turn_right": -2.0}


def run_supervised(spec: Supervised, table: SkillTable, *, report: ReportFn = no_report,
                   should_stop: StopFn = never_stop) -> Motion:
    """The creature's gaits chosen by the supervisor every decision interval and run by its compiled loop."""
    started = time.perf_counter()
    gait: GaitLoop = cached_gait_loop(spec.creature, spec.dt, spec.integrator)
    loop, layout = gait.loop, gait.layout()
    supervisor = Supervisor(spec, table)
    steps = max(1, int(round(spec.decision_interval / loop.dt)))
    limit = int(round(spec.duration / loop.dt))
    z0 = gait.initial_state()
    z, Zs, Ys, Ws, codes, commanded = z0, [], [], [], [], []
    n, status = 0, "succeeded"
    first = loop.output_at(0.0, z0, gait.inputs(1, gait.parameters(REST, spec.fluid))[0])
    com, heading = first[slice(*layout.y["com"])], float(first[slice(*layout.y["heading"])][0])
    while n < limit:
        if should_stop():
            status = "cancelled"
            break
        choice = supervisor.decide(n * loop.dt, com, heading)
        if choice is None:
            break
        spec_gait, command, velocity = choice
        k = min(steps, limit - n)
        W = gait.inputs(k, gait.parameters(spec_gait, spec.fluid))
        W[:, 0] += n * loop.dt
        Z, Y = loop.rollout(z, W)
        Zs.append(Z), Ys.append(Y), Ws.append(W)
        codes += [COMMAND_CODE[command]] * k
        commanded += [velocity] * k
        z, n = Z[-1], n + k
        com = Y[-1, slice(*layout.y["com"])]
        heading = float(Y[-1, slice(*layout.y["heading"])][0])
        if n % int(round(1.0 / loop.dt)) < k:
            report(Progress(iteration=int(n * loop.dt), message=f"t = {n * loop.dt:.1f} s: {command}"))
    if not Zs:
        raise ValueError("the script ends before the first step")
    Z, Y, W = np.vstack(Zs), np.vstack(Ys), np.vstack(Ws)
    times, states, outputs = full_trajectory(loop, z0, W, Z, Y)
    validity = _validity(spec, supervisor, layout, outputs, np.array(codes), np.array(commanded), loop.dt)
    handles = [Handle(name="target", label="target", position=[*spec.seek.target, 0.0],
                      bind={"x": "seek.target.0", "y": "seek.target.1"})] if spec.seek else []
    series = {"heading": outputs[:, slice(*layout.y["heading"])][:, 0],
              "command": np.append(codes, codes[-1]), "commanded_velocity": np.append(commanded, commanded[-1])}
    solver = SolverReport(name="supervisor", status=status, return_status="done" if status == "succeeded" else status,
                          iterations=len(Zs), wall_time_s=time.perf_counter() - started)
    return motion_from_rollout(kind="locomotion", loop=loop, times=times, states=states, outputs=outputs,
                               solver=solver, series=series, validity=validity, handles=handles)


def _validity(spec: Supervised, supervisor: Supervisor, layout, outputs: np.ndarray, codes: np.ndarray,  # noqa: ANN001
              commanded: np.ndarray, dt: float) -> dict[str, float]:
    com = outputs[:, slice(*layout.y["com"])]
    heading = outputs[:, slice(*layout.y["heading"])][:, 0]
    out: dict[str, float] = {"distance_m": float(np.sum(np.linalg.norm(np.diff(com[:, :2], axis=0), axis=1)))}
    if spec.seek is not None:
        out["final_distance_to_target_m"] = float(np.linalg.norm(com[-1, :2] - np.asarray(spec.seek.target)))
        out["arrived"] = float(supervisor.arrived_at is not None)
        if supervisor.arrived_at is not None:
            out["arrival_time_s"] = supervisor.arrived_at
    # each run of move_forward: its speed over the second half against the commanded velocity
    edges = np.flatnonzero(np.diff(np.r_[np.nan, codes, np.nan]) != 0)
    errors = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if codes[a] == 1.0 and (b - a) * dt >= 4.0:
            half = (a + b) // 2
            speed = forward_speed(com[half:b + 1], heading[half:b + 1], dt)
            errors.append(abs(speed - commanded[a]) / commanded[a])
    if errors:
        out["move_forward_speed_error_max"] = float(max(errors))
    return out

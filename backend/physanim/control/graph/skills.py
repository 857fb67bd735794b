"""The hopper's move_forward(v): the `raibert_hopper` graph's numbers that make it hop at v, as a table.

Raibert's foot placement x_f = xdot T_s / 2 + k (xdot - speed) holds a speed, but not exactly the one
asked: T_s / 2 is only an estimate of the neutral point (stance_scale x the last stance), so the hopper
settles a little off `speed` (about +10 % at 1.5 m/s). The table undoes that: at each grid speed v the
`speed` parameter is calibrated (a secant search on measured rollouts) so that the mean speed, measured
over whole hops, is v. Between grid points the numbers are interpolated linearly.

The hopper is left-right symmetric (its body is a centred box, the leg hangs at its middle and every law
is odd in x), so hopping backwards at v is the table's entry at |v| with `speed` negated.

The table also says how fast the commanded speed may change (`acceleration`): a command that jumps from
rest to 1.5 m/s places the foot far behind the neutral point on the first hop and the body pitches over;
ramped at 1 m/s^2 it is not. The supervisor (locomotion.py) ramps every command at that rate.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from physanim.control.graph.scenario import GraphScenario
from physanim.control.graph.segments import SegmentedRun

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
MIRRORED = ("speed",)  # graph numbers that change sign with the direction of travel
PITCH_LIMIT, HEIGHT_LIMIT = 1.0, 0.3  # rad, m: hopping it pitches < 0.3 rad and stays above 0.39 m
TABLE_FILE = "raibert_hopper_skills.json"  # in control/builtin/, written by scripts/make_hopper_skills.py


class HopEntry(BaseModel):
    model_config = _STRICT
    velocity: float = Field(ge=0.0, le=5.0, description="the grid speed (m/s)")
    parameters: dict[str, float] = Field(description="graph numbers by name that make it hop at `velocity`")
    measured_speed: float | None = Field(default=None, description="mean speed measured with them (m/s)")


class HopperSkillTable(BaseModel):
    """move_forward(v) of a graph-driven hopper: graph numbers at grid speeds, interpolated in between."""

    model_config = _STRICT
    creature: Literal["hopper"] = "hopper"
    graph: Literal["raibert_hopper"] = "raibert_hopper"
    dt: float = Field(default=1e-3, description="the step it was calibrated with (s)")
    integrator: Literal["rk4", "euler"] = "rk4"
    acceleration: float = Field(gt=0.0, le=20.0, description="the fastest change of commanded speed (m/s^2)")
    move_forward: list[HopEntry] = Field(min_length=1)

    def velocity_range(self) -> tuple[float, float]:
        vs = [e.velocity for e in self.move_forward]
        return min(vs), max(vs)

    def parameters(self, velocity: float) -> dict[str, float]:
        """The graph numbers for hopping at `velocity` (m/s; negative: backwards, the mirror image)."""
        entries = sorted(self.move_forward, key=lambda e: e.velocity)
        vs = np.array([e.velocity for e in entries])
        speed = abs(velocity)
        if not vs[0] - 1e-9 <= speed <= vs[-1] + 1e-9:
            raise ValueError(f"velocity {velocity} m/s is outside the table's range [{vs[0]}, {vs[-1]}] m/s")
        names = entries[0].parameters.keys()
        out = {n: float(np.interp(speed, vs, [e.parameters[n] for e in entries])) for n in names}
        for n in MIRRORED:
            if n in out and velocity < 0:
                out[n] = -out[n]
        return out


def builtin_hopper_skills() -> HopperSkillTable:
    """The shipped table (scripts/make_hopper_skills.py wrote it)."""
    path = resources.files("physanim.control").joinpath("builtin").joinpath(TABLE_FILE)
    return HopperSkillTable.model_validate(json.loads(path.read_text()))


# --- measuring and calibrating ------------------------------------------------------------------------------


def hopper_scenario(dt: float = 1e-3, integrator: Literal["rk4", "euler"] = "rk4") -> GraphScenario:
    """The preset hopper dropped from its own start (0.8 m up, at rest); the duration is the segments'."""
    return GraphScenario.model_validate({"graph": "raibert_hopper", "dt": dt, "integrator": integrator,
                                         "duration": 1.0})


def ramp(start: float, goal: float, rate: float, interval: float) -> float:
    """One decision interval's move of a reference speed towards its goal at `rate` (m/s^2)."""
    return start + float(np.clip(goal - start, -rate * interval, rate * interval))


def ramp_and_hold(scenario: GraphScenario, numbers: Callable[[float], dict[str, float]], goal: float, *,
                  acceleration: float, hold_s: float, interval: float = 0.1) -> SegmentedRun:
    """From rest: the reference speed ramped to `goal` at `acceleration`, the graph's numbers `numbers(ref)`
    at each interval, then held at the goal's numbers for `hold_s`."""
    run = SegmentedRun(scenario)
    steps = max(1, int(round(interval / scenario.dt)))
    ref = 0.0
    while abs(ref - goal) > 1e-12 and run.status == "succeeded":
        ref = ramp(ref, goal, acceleration, interval)
        run.advance(numbers(ref), steps)
    if run.status == "succeeded":
        run.advance(numbers(goal), int(round(hold_s / scenario.dt)))
    return run


def hop_speed(scenario: GraphScenario, Z: np.ndarray, after: float) -> float:
    """Mean forward speed (m/s) over the whole hops from `after` s on: base_x travel between the first and
    the last lift-off (entering the flight state), so a part of a hop does not bias it."""
    nq, nv = scenario.model.nq, scenario.model.nv
    x = Z[:, scenario.model.coordinate_names().index("base_x")]
    mode = np.rint(Z[:, nq + nv]).astype(int)
    flight = scenario.graph.state_index("flight")
    liftoffs = np.flatnonzero((mode[1:] == flight) & (mode[:-1] != flight)) + 1
    liftoffs = liftoffs[liftoffs * scenario.dt >= after]
    a, b = (liftoffs[0], liftoffs[-1]) if len(liftoffs) >= 2 else (int(after / scenario.dt), len(Z) - 1)
    return float((x[b] - x[a]) / ((b - a) * scenario.dt))


def fell(scenario: GraphScenario, Z: np.ndarray) -> str | None:
    """Why the hopper counts as fallen (body pitch beyond 1 rad, or the body below 0.3 m), or None."""
    names = scenario.model.coordinate_names()
    pitch, height = Z[:, names.index("base_theta")], Z[:, names.index("base_y")]
    over = np.flatnonzero((np.abs(pitch) > PITCH_LIMIT) | (height < HEIGHT_LIMIT))
    if not len(over):
        return None
    k = int(over[0])
    return (f"the hopper fell at t = {k * scenario.dt:.2f} s (body pitch {pitch[k]:.2f} rad, height "
            f"{height[k]:.2f} m; limits {PITCH_LIMIT} rad, {HEIGHT_LIMIT} m)")



def calibrate_speed(scenario: GraphScenario, velocity: float, fixed: dict[str, float], *, acceleration: float,
                    hold_s: float = 10.0, measure_s: float = 6.0, tolerance: float = 2e-3,
                    iterations: int = 10) -> tuple[float, float]:
    """The `speed` parameter whose steady hopping (with the other numbers `fixed`) averages `velocity` m/s:
    a secant search on (measured - velocity), from speed = velocity. Returns (speed, measured speed)."""

    def measured(speed: float) -> float:
        run = ramp_and_hold(scenario, lambda ref: {**fixed, "speed": ref}, speed, acceleration=acceleration,
                            hold_s=hold_s)
        Z = run.run().x
        if run.status != "succeeded" or fell(scenario, Z):
            raise ValueError(f"the hopper falls at speed {speed:.3f} (for {velocity} m/s): {fell(scenario, Z)}")
        return hop_speed(scenario, Z, after=len(Z) * scenario.dt - measure_s)

    if velocity == 0.0:  # symmetric: hopping in place needs no calibration
        return 0.0, measured(0.0)
    s0, m0 = velocity, measured(velocity)
    s1 = velocity * velocity / m0 if m0 > 0 else 0.9 * velocity  # as if speed were proportional
    m1 = measured(s1)
    for _ in range(iterations):
        if abs(m1 - velocity) < tolerance or m1 == m0:
            break
        s0, m0, s1 = s1, m1, s1 + (velocity - m1) * (s1 - s0) / (m1 - m0)
        m1 = measured(s1)
    return (s1, m1) if abs(m1 - velocity) <= abs(m0 - velocity) else (s0, m0)

"""Legged figures' move_forward(v): a control graph's numbers that make the figure go at v, as a table.

A legged creature is data (LEGGED): its graph preset, its shipped table (control/builtin/<graph>_skills.json),
its speed sensor (the graph state whose entries start a cycle, a hop or a stride, so a speed is measured
over whole cycles), the body pitch and height beyond which it has fallen, and the numbers that change sign
backwards if it is left-right symmetric. The table holds, at each grid speed v, the graph numbers that
make it go at v (measured); between grid points the numbers are interpolated linearly. It also says how
fast the commanded speed may change (`acceleration`): the supervisor (locomotion.py) ramps every command at
that rate.

The hopper (`raibert_hopper`, scripts/make_hopper_skills.py): Raibert's foot placement x_f = xdot T_s / 2 +
k (xdot - speed) holds a speed, but not exactly the one asked: T_s / 2 is only an estimate of the neutral
point (stance_scale x the last stance), so the hopper settles a little off `speed` (about +10 % at 1.5 m/s).
At each grid speed the `speed` parameter is calibrated (a secant search on measured rollouts) so that the
mean speed over whole hops is v. The hopper is left-right symmetric (its body is a centred box, the leg
hangs at its middle and every law is odd in x), so hopping backwards at v is the entry at |v| with `speed`
negated. A command that jumps from rest to 1.5 m/s places the foot far behind the neutral point on the first
hop and the body pitches over; ramped at 1 m/s^2 it does not.

The biped (`simbicon_walk`, scripts/make_biped_skills.py): SIMBICON has no speed parameter; its speed comes
from the step time `dt0` and the torso's lean `torso_target` (and its balance gains). At each grid speed
those two are tuned by CMA-ES (tune_numbers: the objective vocabulary of `tune`, speed plus an upright
torso, each grid point anchored to its neighbour's numbers so that neighbours are one family of gaits),
then `torso_target` is calibrated by the same secant search so that the mean speed over whole strides is v.
The knees bend one way, so it is not its own mirror image: it walks forward only, and its table's 0 m/s
entry is stepping in place (SIMBICON's states 0 and 2 end on a timer: it never stands still).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from physanim.control.graph.scenario import GraphScenario
from physanim.control.graph.segments import SegmentedRun
from physanim.control.graph.tuning import GraphTunable
from physanim.control.objectives import ObjectiveTerm
from physanim.control.pool import candidate_map
from physanim.control.tuning import TuneResult, cma_tune

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


@dataclass(frozen=True)
class Leap:
    """How a creature that leaps boxes (obstacles.Leaper) pushes, measured."""

    share: float  # of its leg's compression, what extra thrust works over: m d(v^2) / 2 dF / compression
    liftoff: float  # m/s: its lift-off speed cruising at its table's top speed (its lowest full-thrust leap)
    compression: float  # m: its leg's compression then
    hardest: float  # m/s: the fastest lift-off whose landing it was measured to take without falling
    sink: tuple[float, float]  # (a, b): landing from a lift-off at v m/s its body sinks to a - b v (m)


@dataclass(frozen=True)
class Legged:
    """A legged creature as data: what its supervisor, its calibration and its checks need to know."""

    name: str
    graph: str  # its control graph preset (control/graph/presets.py), with the preset's own start
    cycle_state: str  # entering this graph state starts a cycle (a hop, a stride): speeds over whole cycles
    pitch_limit: float  # rad: a body pitch beyond it is a fall
    height_limit: float  # m: the body below it is a fall
    mirrored: tuple[str, ...] = ()  # graph numbers negated backwards (left-right symmetric); () forward only
    seek_lead: float = 0.0  # s: a seek aims from where it will be this long on at its speed (its gait's lag)
    goes: str = "hops"  # words: how it moves
    leap: Leap | None = None  # it leaps boxes on the floor

    @property
    def table_file(self) -> str:
        return f"{self.graph}_skills.json"


LEGGED: dict[str, Legged] = {
    # hopping it pitches < 0.3 rad and stays above 0.39 m
    # the extra lift-off energy per newton of extra thrust in one stance, m d(v^2) / 2 dF, is 0.80-0.87 of the
    # leg's compression in it over thrusts 0-300 N at 0.5-1.5 m/s; at 1.5 m/s it lifts off at 1.69 m/s after
    # a 0.139 m compression (the least of its speeds: the lowest full-thrust leap); landings from lift-offs of
    # 2.8-4.2 m/s (full thrust twice running at 1 and 1.5 m/s) sink the body to 0.37-0.28 m, about
    # 0.50 - 0.053 v: from 3.6 m/s to 0.31 m, just above its fall height of 0.3 m
    "hopper": Legged("hopper", "raibert_hopper", "flight", 1.0, 0.3, mirrored=("speed",),
                     leap=Leap(share=0.83, liftoff=1.69, compression=0.139, hardest=3.6, sink=(0.50, 0.053))),
    # walking 0-1 m/s its torso pitches < 0.4 rad and its hips stay above 0.88 m; its speed lags its numbers
    # by about 1.5 s (docs/control_graph.md)
    "biped": Legged("biped", "simbicon_walk", "state0", 0.8, 0.75, seek_lead=1.5, goes="walks"),
}


class SkillEntry(BaseModel):
    model_config = _STRICT
    velocity: float = Field(ge=0.0, le=5.0, description="the grid speed (m/s)")
    parameters: dict[str, float] = Field(description="graph numbers by name that make it go at `velocity`")
    measured_speed: float | None = Field(default=None, description="mean speed measured with them (m/s)")


class GraphSkillTable(BaseModel):
    """move_forward(v) of a graph-driven legged creature: graph numbers at grid speeds, interpolated in between."""

    model_config = _STRICT
    creature: Literal["hopper", "biped"] = "hopper"
    graph: str = Field(default="raibert_hopper", description="the creature's graph preset")
    dt: float = Field(default=1e-3, description="the step it was calibrated with (s)")
    integrator: Literal["rk4", "euler"] = "rk4"
    acceleration: float = Field(gt=0.0, le=20.0, description="the fastest change of commanded speed (m/s^2)")
    slowest: float = Field(default=0.0, ge=0.0, le=5.0, description="the slowest move_forward it holds (m/s); "
                           "slower is only rest, the table's 0")
    move_forward: list[SkillEntry] = Field(min_length=1)

    @model_validator(mode="after")
    def _of_its_creature(self) -> GraphSkillTable:
        if self.graph != LEGGED[self.creature].graph:
            raise ValueError(f"graph: the {self.creature}'s table is of its graph {LEGGED[self.creature].graph!r}")
        return self

    @property
    def legged(self) -> Legged:
        return LEGGED[self.creature]

    def velocity_range(self) -> tuple[float, float]:
        vs = [e.velocity for e in self.move_forward]
        return min(vs), max(vs)

    def command_range(self) -> tuple[float, float]:
        """The speeds move_forward takes (m/s): from `slowest` to the top of the grid."""
        low, high = self.velocity_range()
        return max(low, self.slowest), high

    def signed_range(self) -> tuple[float, float]:
        """The reference speeds it can be given, backwards negative: a mirrored creature's -top to top."""
        low, high = self.velocity_range()
        return (-high if self.legged.mirrored else low), high

    def parameters(self, velocity: float) -> dict[str, float]:
        """The graph numbers for going at `velocity` (m/s; negative: backwards, the mirror image)."""
        entries = sorted(self.move_forward, key=lambda e: e.velocity)
        vs = np.array([e.velocity for e in entries])
        mirrored = self.legged.mirrored
        speed = abs(velocity) if mirrored else velocity
        if not vs[0] - 1e-9 <= speed <= vs[-1] + 1e-9:
            raise ValueError(f"velocity {velocity} m/s is outside the table's range [{vs[0]}, {vs[-1]}] m/s")
        names = entries[0].parameters.keys()
        out = {n: float(np.interp(speed, vs, [e.parameters[n] for e in entries])) for n in names}
        for n in mirrored:
            if n in out and velocity < 0:
                out[n] = -out[n]
        return out


@cache
def _shipped(creature: str) -> GraphSkillTable:
    path = resources.files("physanim.control").joinpath("builtin").joinpath(LEGGED[creature].table_file)
    return GraphSkillTable.model_validate(json.loads(path.read_text()))


def shipped_table(creature: str) -> GraphSkillTable:
    """The creature's shipped table (scripts/make_<creature>_skills.py wrote it)."""
    if creature not in LEGGED:
        raise ValueError(f"no legged creature named {creature!r}; known: {', '.join(LEGGED)}")
    return _shipped(creature).model_copy(deep=True)


# --- measuring and calibrating ------------------------------------------------------------------------------


def legged_scenario(creature: str, dt: float = 1e-3, integrator: Literal["rk4", "euler"] = "rk4",
                    duration: float = 1.0, parameters: Mapping[str, float] | None = None) -> GraphScenario:
    """The creature's graph preset from the preset's own start (the hopper dropped from 0.8 m at rest, the
    biped standing, moving at 0.3 m/s); the duration is the segments' (or a whole run's)."""
    return GraphScenario.model_validate({"graph": LEGGED[creature].graph, "dt": dt, "integrator": integrator,
                                         "duration": duration, "parameters": dict(parameters or {})})


def ramp(start: float, goal: float, rate: float, interval: float) -> float:
    """One decision interval's move of a reference speed towards its goal at `rate` (m/s^2)."""
    return start + float(np.clip(goal - start, -rate * interval, rate * interval))


def ramp_and_hold(scenario: GraphScenario, numbers: Callable[[float], dict[str, float]], goal: float, *,
                  acceleration: float, hold_s: float, interval: float = 0.1, start: float = 0.0) -> SegmentedRun:
    """From the scenario's start: the reference speed ramped from `start` to `goal` at `acceleration`, the
    graph's numbers `numbers(ref)` at each interval, then held at the goal's numbers for `hold_s`."""
    run = SegmentedRun(scenario)
    steps = max(1, int(round(interval / scenario.dt)))
    ref = start
    while abs(ref - goal) > 1e-12 and run.status == "succeeded":
        ref = ramp(ref, goal, acceleration, interval)
        run.advance(numbers(ref), steps)
    if run.status == "succeeded":
        run.advance(numbers(goal), int(round(hold_s / scenario.dt)))
    return run


def cycle_speed(creature: Legged, scenario: GraphScenario, Z: np.ndarray, after: float) -> float:
    """Mean forward speed (m/s) over the whole cycles from `after` s on: base_x travel between the first and
    the last entry into the creature's cycle state (a lift-off, a right foot strike), so a part of a cycle
    does not bias it."""
    nq, nv = scenario.model.nq, scenario.model.nv
    x = Z[:, scenario.model.coordinate_names().index("base_x")]
    mode = np.rint(Z[:, nq + nv]).astype(int)
    state = scenario.graph.state_index(creature.cycle_state)
    starts = np.flatnonzero((mode[1:] == state) & (mode[:-1] != state)) + 1
    starts = starts[starts * scenario.dt >= after]
    a, b = (starts[0], starts[-1]) if len(starts) >= 2 else (int(after / scenario.dt), len(Z) - 1)
    return float((x[b] - x[a]) / ((b - a) * scenario.dt))


def fell(creature: Legged, scenario: GraphScenario, Z: np.ndarray, t0: float = 0.0) -> str | None:
    """Why the creature counts as fallen (body pitch or height beyond its limits), or None; Z's first row is the
    state at t0 (s)."""
    names = scenario.model.coordinate_names()
    pitch, height = Z[:, names.index("base_theta")], Z[:, names.index("base_y")]
    over = np.flatnonzero((np.abs(pitch) > creature.pitch_limit) | (height < creature.height_limit))
    if not len(over):
        return None
    k = int(over[0])
    return (f"the {creature.name} fell at t = {t0 + k * scenario.dt:.2f} s (body pitch {pitch[k]:.2f} rad, height "
            f"{height[k]:.2f} m; limits {creature.pitch_limit} rad, {creature.height_limit} m)")


def steady_speed(creature: Legged, scenario: GraphScenario, numbers: Callable[[float], dict[str, float]],
                 goal: float, *, acceleration: float, hold_s: float, measure_s: float) -> float:
    """The mean speed over whole cycles of the last `measure_s` of ramp_and_hold; a fall is a ValueError."""
    run = ramp_and_hold(scenario, numbers, goal, acceleration=acceleration, hold_s=hold_s)
    Z = run.run().x
    down = fell(creature, scenario, Z) if run.status == "succeeded" else run.message
    if down:
        raise ValueError(down)
    return cycle_speed(creature, scenario, Z, after=len(Z) * scenario.dt - measure_s)


def secant(measure: Callable[[float], float], velocity: float, x0: float, second: Callable[[float], float], *,
           tolerance: float = 2e-3, iterations: int = 10) -> tuple[float, float]:
    """The number x whose measure(x) is `velocity`: a secant search on (measure - velocity) from x0, the second
    guess second(measure(x0)). Returns (x, measured), the best seen of the last two."""
    m0 = measure(x0)
    s0, s1 = x0, second(m0)
    m1 = measure(s1)
    for _ in range(iterations):
        if abs(m1 - velocity) < tolerance or m1 == m0:
            break
        s0, m0, s1 = s1, m1, s1 + (velocity - m1) * (s1 - s0) / (m1 - m0)
        m1 = measure(s1)
    return (s1, m1) if abs(m1 - velocity) <= abs(m0 - velocity) else (s0, m0)


def tune_numbers(scenario: GraphScenario, bounds: Mapping[str, tuple[float, float]], terms: list[ObjectiveTerm], *,
                 anchor: float = 0.0, generations: int = 10, population: int | None = 8, sigma: float = 0.2,
                 seed: int = 1, processes: int = 1) -> tuple[dict[str, float], TuneResult]:
    """CMA-ES (the `tune` task's: control/tuning.py) on the named graph numbers within `bounds`, from the
    scenario's own values, for the objective `terms` over one run of the scenario (graph/tuning.py's rollouts,
    on `processes` workers). `anchor` > 0 adds anchor |x - x_start|^2 (x scaled to the unit cube of the bounds),
    which keeps a grid point's numbers near its neighbour's (skills.py does the same for the swimmer)."""
    tunable = GraphTunable(scenario.model_dump(mode="json"), scenario)
    names, p0 = tunable.numbers()
    tuned = list(bounds)
    index = [names.index(n) for n in tuned]
    lower, upper = (np.array([bounds[n][k] for n in tuned], dtype=float) for k in (0, 1))
    x_start = np.clip(p0[index], lower, upper)
    with candidate_map(tunable.problem(index, terms), processes) as rollouts:

        def objective(xs: list[np.ndarray]) -> list[float]:
            return [v + anchor * float(np.sum(((x - x_start) / (upper - lower)) ** 2))
                    for v, x in zip(rollouts(xs), xs, strict=True)]

        result = cma_tune(objective, x0=x_start, lower=lower, upper=upper, sigma0=sigma, population=population,
                          generations=generations, seed=seed)
    return dict(zip(tuned, result.x.tolist(), strict=True)), result

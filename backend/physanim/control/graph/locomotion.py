"""Legged creatures' skills sequenced: a supervisor over a creature's control graph, from a script or a seek.

The creature is data (skills.LEGGED: the hopper under `raibert_hopper`, the biped under `simbicon_walk`) and
so is its move_forward(v) (its shipped table, skills.GraphSkillTable); everything here is the same for both.
Every `decision_interval` the supervisor picks a goal speed (a script's move_forward or rest, or the seek
law below), moves its reference speed towards the goal at the table's acceleration (a jump in command
tips the hopper over), and hands the graph the table's numbers for the reference speed. The compiled
step takes the numbers as an input and keeps the graph's own state (active state, memories, clock), so
each interval is one more segment of the same rollout (segments.py): nothing is rebuilt or reset.

rest is the table's 0 m/s: the hopper hops in place, the biped steps in place (SIMBICON never stands still).

seek: the target is a point on the floor (x, m). The goal speed is v = sign(e) min(velocity, SEEK_GAIN |e|)
for the distance e = target - x: full speed far away, slowing in proportion as it nears, so the creature's
lag (a hop or a step or two) does not carry it past. Within `arrive_radius` it has arrived: the command
becomes rest with the same law holding it at the target (a drift of a few cm is stepped back), and the
motion ends `hold` s later. The goal is kept within what the table can do: the hopper goes backwards (the
mirror image of its table), the biped only forwards (a target behind its start is refused; past the
target it steps in place).

A creature whose body pitches or sinks beyond its limits (skills.Legged) has fallen: the run ends there,
failed, saying when and how (skills.fell), never a succeeded motion.

obstacles (the hopper): boxes on the floor. Every step is checked against them and a collision ends the run
failed, saying what hit which box where and when; near a box the run goes in 10 ms pieces so that the
hopper's sensor trigger (obstacles.Leaper) sees each touchdown and sets that stance's thrust to leap it.
"""

from __future__ import annotations

import time
from typing import Annotated, Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from physanim.control.graph.obstacles import CHUNK_S, GAP, BoxCheck, Leaper, Obstacle, leap_reach
from physanim.control.graph.presets import INITIAL_STATES
from physanim.control.graph.scenario import graph_motion
from physanim.control.graph.segments import SegmentedRun
from physanim.control.graph.skills import LEGGED, GraphSkillTable, Legged, fell, legged_scenario, ramp
from physanim.dynamics.figure import Figure
from physanim.models.geometry import BodyDisplay, Geometry
from physanim.motion import Handle, Motion, SolverReport
from physanim.progress import Progress, ReportFn, StopFn, never_stop, no_report

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
SEEK_GAIN = 0.5  # 1/s: goal speed per metre to go near the target (an e-folding of 2 s as it arrives)
MEASURED_S = 4.0  # a move_forward at least this long has its speed checked (over its second half)
START_CLEARANCE = 0.3  # m: a box at least this far from the figure at its start (its first hops wander)
SPEED_WINDOW = 1.0  # s: the seek's speed estimate is the mean over this long (a step or two of the biped)


class FloorSeek(BaseModel):
    """Go to a point on the floor and stop there (the hopper hops in place, the biped steps in place)."""

    model_config = _STRICT
    target: float = Field(ge=-100.0, le=100.0, description="x of the point on the floor to go to (m); the biped "
                          "walks forward only, so its target is ahead of its start (x = 0)")
    velocity: float = Field(default=0.75, gt=0.0, le=5.0, description="cruising speed (m/s)")
    arrive_radius: float = Field(default=0.3, gt=0.0, le=10.0, description="arrived within this distance (m); "
                                 "hopping in place the hopper rocks by about 0.1 m, so less than 0.15 is hard "
                                 "to hold")
    hold: float = Field(default=3.0, ge=0.0, le=60.0, description="stay at the target this long (s)")


class Legwork(Protocol):
    """What a legged creature's supervisor runs: a script of commands (move_forward, rest) or a seek, and a step."""

    script: list | None
    seek: FloorSeek | None
    duration: float
    dt: float
    integrator: Literal["rk4", "euler"]
    decision_interval: float
    # and, read with getattr (a spec without them has none): obstacles: list[Obstacle]


def start_x(table: GraphSkillTable) -> float:
    """Where the creature's graph preset starts it on the floor (base_x, m)."""
    return float(INITIAL_STATES.get(table.graph, {}).get("q0", {}).get("base_x", 0.0))


def check_commands(table: GraphSkillTable, script: list | None, seek: FloorSeek | None) -> None:
    """A clear error for what the creature cannot do: turn, a speed outside its table, a target behind it
    when it goes forward only."""
    creature = table.legged
    low, high = table.command_range()
    for k, c in enumerate(script or []):
        if c.command not in ("move_forward", "rest"):
            raise ValueError(f"command {k} ({c.command}): the {creature.name} {creature.goes} in a plane and cannot "
                             "turn; its commands are move_forward and rest")
        if c.command == "move_forward" and not low - 1e-9 <= c.velocity <= high + 1e-9:
            raise ValueError(f"command {k}: move_forward velocity {c.velocity} m/s is outside the {creature.name}'s "
                             f"table, [{low}, {high}] m/s")
    if seek is not None:
        if not low - 1e-9 <= seek.velocity <= high + 1e-9:
            raise ValueError(f"velocity {seek.velocity} m/s is outside the {creature.name}'s table, "
                             f"[{low}, {high}] m/s")
        if table.signed_range()[0] >= 0 and seek.target < start_x(table):
            raise ValueError(f"target {seek.target} m: the {creature.name} {creature.goes} forward only and starts at "
                             f"x = {start_x(table)} m, so a target behind it is out of reach")


def check_obstacles(creature: str, obstacles: list[Obstacle], seek: FloorSeek | None) -> None:
    """A clear error (naming obstacles.k.<field>) for a box the creature cannot leap: a creature that does not
    leap, a box over its start or its target, a box taller than its full-thrust leap lifts its foot."""
    legged = LEGGED.get(creature)
    if legged is None or legged.leap is None:
        raise ValueError(f"obstacles: only the hopper leaps boxes on the floor (not the {creature})")
    scenario = legged_scenario(legged.name)
    figure = Figure.of(scenario.model)
    start = initial_state_x(scenario, figure)
    reach = leap_reach(scenario, legged.leap)
    for k, box in enumerate(obstacles):
        if box.near - START_CLEARANCE < start[1] and box.far + START_CLEARANCE > start[0]:
            raise ValueError(f"obstacles.{k}.x: the box spans x = {box.near:.2f} to {box.far:.2f} m, over the "
                             f"{legged.name}'s start (its body and leg span x = {start[0]:.2f} to {start[1]:.2f} m); "
                             f"keep it {START_CLEARANCE} m clear of them")
        if box.height > reach - GAP:
            raise ValueError(f"obstacles.{k}.height: {box.height} m is too tall for the {legged.name}: with its leg's "
                             f"full thrust its foot rises about {reach:.2f} m, and it keeps {GAP} m above a box")
        if seek is not None and box.near - seek.arrive_radius < seek.target < box.far + seek.arrive_radius:
            raise ValueError(f"obstacles.{k}.x: the box spans x = {box.near:.2f} to {box.far:.2f} m, at the seek's "
                             f"target {seek.target} m (within its arrive_radius); the {legged.name} cannot stop on it")


def initial_state_x(scenario, figure: Figure) -> tuple[float, float]:  # noqa: ANN001
    """The x extent (m) of the figure's shapes at its preset's start."""
    from physanim.control.graph.obstacles import figure_shapes, shape_ends
    from physanim.control.graph.scenario import initial_state

    shapes = figure_shapes(figure)
    q = initial_state(scenario)[None, :figure.nq]
    a, b = shape_ends(figure, shapes, q)
    r = np.array([s.radius for s in shapes])
    xs = np.r_[a[0, :, 0] - r, a[0, :, 0] + r, b[0, :, 0] - r, b[0, :, 0] + r]
    return float(xs.min()), float(xs.max())


COMMAND_CODE = {"rest": 0.0, "move_forward": 1.0}
Choice = Annotated[tuple[float, str, float], "goal speed (m/s, signed), command, commanded velocity"]


class FloorSupervisor:
    """The goal speed for the next interval, from the script or the distance to the target."""

    def __init__(self, spec: Legwork, table: GraphSkillTable):
        self.spec, self.lead = spec, table.legged.seek_lead
        self.lowest, self.highest = table.signed_range()
        self.index, self.started = 0, 0.0
        self.arrived_at: float | None = None
        self.track: list[tuple[float, float]] = []  # (t, x) at each decision, for the seek's speed estimate

    def speed(self, t: float, x: float) -> float:
        """The mean speed (m/s) over the last SPEED_WINDOW s of decisions (0 before the second)."""
        self.track.append((t, x))
        while len(self.track) > 2 and self.track[1][0] <= t - SPEED_WINDOW + 1e-9:
            self.track.pop(0)
        (t0, x0) = self.track[0]
        return (x - x0) / (t - t0) if t > t0 else 0.0

    def decide(self, t: float, x: float) -> Choice | None:
        if self.spec.seek is not None:
            return self._seek(t, x)
        script = self.spec.script or []
        while self.index < len(script):
            c = script[self.index]
            if t - self.started < c.duration - 1e-9:
                if c.command == "rest":
                    return 0.0, "rest", 0.0
                return c.velocity, "move_forward", c.velocity
            self.index, self.started = self.index + 1, t
        return None

    def _seek(self, t: float, x: float) -> Choice | None:
        seek = self.spec.seek
        assert seek is not None
        e = seek.target - x
        if self.arrived_at is None and abs(e) < seek.arrive_radius:
            self.arrived_at = t
        ahead = e - self.lead * self.speed(t, x) if self.lead else e  # from where it will be, `lead` s on
        goal = float(np.clip(np.sign(ahead) * min(seek.velocity, SEEK_GAIN * abs(ahead)), self.lowest, self.highest))
        if self.arrived_at is not None:
            return None if t >= self.arrived_at + seek.hold - 1e-9 else (goal, "rest", goal)
        return goal, "move_forward", goal


def run_legged(spec: Legwork, table: GraphSkillTable, *, report: ReportFn = no_report,
               should_stop: StopFn = never_stop, leap: bool = True) -> Motion:
    """The table's creature's graph run segment by segment with the numbers the supervisor chose for each.
    With `obstacles` on the floor every step is checked against them (a collision ends the run failed), and
    near one the hopper's leap (obstacles.Leaper) sets each stance's thrust; leap=False leaves it out (the
    hopper hops on at its table's numbers)."""
    started = time.perf_counter()
    creature = table.legged
    scenario = legged_scenario(creature.name, spec.dt, spec.integrator)
    run = SegmentedRun(scenario)
    obstacles = list(getattr(spec, "obstacles", None) or [])
    check = BoxCheck(Figure.of(scenario.model), obstacles) if obstacles else None
    leaper = Leaper(scenario, obstacles, creature.leap) if obstacles and leap and creature.leap else None
    setup = time.perf_counter() - started
    supervisor = FloorSupervisor(spec, table)
    steps = max(1, int(round(spec.decision_interval / spec.dt)))
    chunk = max(1, int(round(CHUNK_S / spec.dt)))
    limit = int(round(spec.duration / spec.dt))
    ix = scenario.model.coordinate_names().index("base_x")
    nq = scenario.model.nq
    ref, codes, commanded, refs = 0.0, [], [], []
    status, said, n = "succeeded", "", 0
    while n < limit and status == "succeeded":
        if should_stop():
            status, said = "cancelled", f"stopped at t = {n * spec.dt:.2f} s"
            break
        choice = supervisor.decide(n * spec.dt, float(run.state[ix]))
        if choice is None:
            break
        goal, command, velocity = choice
        ref = ramp(ref, goal, table.acceleration, spec.decision_interval)
        k = min(steps, limit - n)
        numbers = table.parameters(ref)
        done = 0
        while done < k:  # near a box the leap needs to see each touchdown: pieces of `chunk` steps
            piece = min(chunk, k - done) if leaper is not None and leaper.near(float(run.state[ix])) else k - done
            part = run.advance(numbers | (leaper.numbers(run.state) if leaper is not None else {}), piece)
            t0 = (n + done) * spec.dt
            done += part.steps
            codes += [COMMAND_CODE[command]] * part.steps
            commanded += [velocity] * part.steps
            refs += [ref] * part.steps
            if leaper is not None:
                leaper.see(part.x[1:])
            down = fell(creature, scenario, part.x, t0=t0)
            hit = check.collision(part.x[1:, :nq], t0 + spec.dt, spec.dt) if check is not None else None
            if part.status != "succeeded" or down or hit:
                status, said = "failed", part.message if part.status != "succeeded" else (hit or down)
                break
        n += done
        if n % int(round(1.0 / spec.dt)) < k:
            report(Progress(iteration=int(n * spec.dt), message=f"t = {n * spec.dt:.1f} s: {command} "
                                                                 f"{velocity:+.2f} m/s"))
    whole = run.run()
    if not whole.steps:
        raise ValueError("the script ends before the first step")
    series = {"command": np.append(codes, codes[-1]), "commanded_velocity": np.append(commanded, commanded[-1]),
              "reference_velocity": np.append(refs, refs[-1])}
    validity = _validity(spec, creature, scenario, supervisor, whole.x, series, status == "failed" and bool(said))
    if check is not None:
        for k, clearance in enumerate(check.clearances(whole.x[:, :nq]), start=1):
            if clearance is not None:
                validity[f"obstacle_{k}_clearance_m"] = clearance
        validity["obstacles_hit"] = float(status == "failed" and " hit obstacle " in said)
        validity["hops"] = float(hops(scenario, creature, whole.x))
        if leaper is not None:
            validity["leaps"] = float(leaper.leaps)
    handles = [Handle(name="target", label="target", position=[spec.seek.target, 0.0, 0.0],
                      bind={"x": "seek.target"})] if spec.seek else []
    handles += [Handle(name=f"obstacle_{k}", label=f"obstacle {k}", position=[box.x, box.height, 0.0],
                       bind={"x": f"obstacles.{k - 1}.x", "y": f"obstacles.{k - 1}.height"})
                for k, box in enumerate(obstacles, start=1)]
    solver = SolverReport(name=f"{creature.name}-supervisor-{spec.integrator}", status=status,
                          return_status=said or f"done after {whole.steps} steps", iterations=len(run.outputs),
                          wall_time_s=time.perf_counter() - started, setup_s=setup)
    return graph_motion(scenario, whole, kind="locomotion", every=None, solver=solver, series=series,
                        validity=validity, handles=handles, extra_bodies=obstacle_bodies(obstacles))


def hops(scenario, creature: Legged, Z: np.ndarray) -> int:  # noqa: ANN001
    """How many times the run entered the creature's cycle state (the hopper's lift-offs)."""
    nq, nv = scenario.model.nq, scenario.model.nv
    state = scenario.graph.state_index(creature.cycle_state)
    inside = np.rint(Z[:, nq + nv]).astype(int) == state
    return int(np.count_nonzero(inside[1:] & ~inside[:-1]))


def obstacle_bodies(obstacles: list[Obstacle]) -> dict[str, tuple[BodyDisplay, list[float]]]:
    """The boxes as still scene bodies of the Motion (as the Luxo jump's obstacle is drawn)."""
    out = {}
    for k, box in enumerate(obstacles, start=1):
        shape = Geometry(type="box", size=[box.width, box.height, 0.3], position=(0.0, box.height / 2, 0.0),
                         color="#a0522d")
        out[f"obstacle_{k}"] = (BodyDisplay(name=f"obstacle_{k}", geometry=[shape]), [box.x, 0.0, 0.0])
    return out


def _validity(spec: Legwork, creature: Legged, scenario, supervisor: FloorSupervisor,  # noqa: ANN001
              Z: np.ndarray, series: dict[str, np.ndarray], failed: bool) -> dict[str, float]:
    names, dt = scenario.model.coordinate_names(), spec.dt
    x, pitch, height = (Z[:, names.index(c)] for c in ("base_x", "base_theta", "base_y"))
    out = {"distance_m": float(np.abs(np.diff(x)).sum()), "travel_m": float(x[-1] - x[0]),
           "max_pitch_rad": float(np.abs(pitch).max()), "min_height_m": float(height.min()),
           "fell": float(failed and fell(creature, scenario, Z) is not None)}
    if spec.seek is not None:
        out["final_distance_to_target_m"] = float(abs(x[-1] - spec.seek.target))
        out["arrived"] = float(supervisor.arrived_at is not None)
        if supervisor.arrived_at is not None:
            out["arrival_time_s"] = supervisor.arrived_at
            after = int(round(supervisor.arrived_at / dt))
            out["max_distance_after_arrival_m"] = float(np.abs(x[after:] - spec.seek.target).max())
    # each run of one command (and velocity): a move_forward's speed over its second half against the command,
    # and a rest's speed
    codes, commanded = series["command"][:-1], series["commanded_velocity"][:-1]
    changed = (np.diff(np.r_[np.nan, codes, np.nan]) != 0) | (np.diff(np.r_[np.nan, commanded, np.nan]) != 0)
    edges = np.flatnonzero(changed)
    errors, rests = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if (b - a) * dt < MEASURED_S or spec.seek is not None:
            continue
        half = (a + b) // 2
        speed = (x[b] - x[half]) / ((b - half) * dt)
        if codes[a] == 1.0:
            errors.append(abs(speed - commanded[a]) / commanded[a])
        else:
            rests.append(abs(speed))
    if errors:
        out["move_forward_speed_error_max"] = float(max(errors))
    if rests:
        out["rest_speed_max_mps"] = float(max(rests))
    return out

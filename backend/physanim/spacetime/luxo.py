"""The Luxo jump (Witkin & Kass 1988): the lamp starts at rest, jumps to a target point on the
floor, and lands at rest. A preset of the spacetime engine: it only declares the problem.

Schedule: take-off stance (heel and toe on the floor), then per hop a flight and a stance; the
last stance is the landing. Phase durations are given (as W&K's animator gave them), or free
within [1/2, 2] times the given ones with a cost on the total time. Constraints: the standing
pose at rest at both ends (the base held by its contacts), the base at the target when it lands,
the model's torque limits (times `torque_scale`), joint ranges of a desk lamp, head and knee
above the floor, and an optional obstacle half-way. Objective: the integral of squared torques.
Anticipation (the crouch before take-off) and follow-through (absorbing the landing) are not
asked for: they come out of the optimization.

Validity figures of a jump: how well it lands, and whether its own torques reproduce it.
- `landing_error_m`: the optimized base at touchdown against the target (the constraint);
- `resimulated_flight_landing_error_m`: the last flight re-simulated on a 10x finer step, without
  contact, from the optimized take-off state, under the optimized torques: the base's distance from
  the target at the optimized touchdown time. Only gravity and the torques act in flight, so this
  tests the transcription's dynamics and nothing else;
- `resimulated_flight_base_error_m`: the same replay's base against the optimized base (x, y);
- `resimulated_motion_end_error_m`: the whole motion re-simulated from its start, stance phases on
  the model's spring-damper ground (smoothed Coulomb friction, no static friction): the base's final
  distance from the target. Open-loop torques on a compliant floor drift, so this is large; it is
  reported, not asserted;
- `com_dip_before_takeoff_m`: how far the centre of mass sinks below its start height before
  take-off (anticipation).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from physanim.dynamics.figure import Figure
from physanim.models.fields import scene_slider
from physanim.models.geometry import BodyDisplay, Geometry
from physanim.models.library import load_model
from physanim.motion import Handle, Motion
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.spacetime import solve as engine
from physanim.spacetime.motion import solution_motion
from physanim.spacetime.problem import Problem
from physanim.spacetime.solve import Solution
from physanim.spacetime.transcription import Guess, TranscriptionName
from physanim.spacetime.validity import prepare_resimulation, resimulate, resimulate_phase

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
STAND = {"ankle": -0.4, "knee": 0.9, "neck": -0.5}  # rad: a lamp's rest pose, Z-shaped, head level
JOINT_RANGES = {"ankle": (-1.2, 1.2), "knee": (0.0, 2.6), "neck": (-2.0, 1.0)}  # rad
ABOVE_FLOOR = [{"body": "leg_upper"}, {"body": "head"}, {"body": "head", "point": [0.12, 0.0, 0.0]}]


class Target(BaseModel):
    model_config = _STRICT

    x: float = Field(default=0.3, ge=-1.5, le=1.5, description="where the base lands on the floor (m)")


class ObstacleSpec(BaseModel):
    model_config = _STRICT

    height: float = Field(gt=0.0, le=0.5, description="height of the box to clear (m)")
    x: float | None = Field(default=None, ge=-1.5, le=1.5, description="its centre (m); default half-way")
    width: float = Field(default=0.04, gt=0.0, le=0.5, description="its extent along x (m)")


class Durations(BaseModel):
    model_config = _STRICT

    takeoff: float = Field(default=0.4, gt=0.05, le=5.0, description="first stance: crouch and push (s)")
    flight: float | None = Field(default=None, gt=0.05, le=5.0,
                                 description="each flight (s); default 0.25, over an obstacle 0.3 or more")
    landing: float = Field(default=0.4, gt=0.05, le=5.0, description="each stance after a flight (s)")


class LuxoJump(BaseModel):
    """A Luxo jump to `target.x`."""

    model_config = _STRICT

    model: Literal["luxo"] = Field(default="luxo", description="the lamp")
    target: Target = Field(default_factory=Target)
    obstacle: ObstacleSpec | None = None
    hops: int = Field(default=1, ge=1, le=4, description="jumps in a row; only the last landing is at the target")
    durations: Durations = Field(default_factory=Durations)
    free_durations: bool = Field(default=False, description="durations free in [1/2, 2] x the given ones")
    time_weight: float = Field(default=1.0, ge=0.0, le=1e4, description="cost per second of motion when free")
    base_mass_scale: float = Field(default=1.0, ge=0.25, le=4.0, json_schema_extra=scene_slider(0.25, 4.0),
                                   description="factor on the base's mass and inertia")
    torque_scale: float = Field(default=1.0, gt=0.0, le=10.0, json_schema_extra=scene_slider(0.25, 3.0),
                                description="factor on the model's torque limits")
    friction: float | None = Field(default=None, ge=0.0, le=5.0, description="friction coefficient the plan may use "
                                   "(default: the ground's, 0.9); below it, a margin for a replay in simulation")
    contact_margin: float = Field(default=0.0, ge=0.0, le=50.0, description="N each of heel and toe push at least "
                                  "in every stance, inside the friction cone by as much: a margin for a replay")
    transcription: TranscriptionName = Field(default="hermite_simpson")
    steps: int = Field(default=40, ge=12, le=600, description="time steps (intervals) in all, shared by duration")
    max_iterations: int = Field(default=500, ge=1, le=5000, description="IPOPT iteration limit")

    @model_validator(mode="after")
    def _obstacle_between(self) -> LuxoJump:
        if self.obstacle is not None and self.obstacle.x is not None:
            lo, hi = sorted((0.0, self.target.x))
            if not lo < self.obstacle.x < hi:
                raise ValueError(f"obstacle.x ({self.obstacle.x} m) must lie between the start (0) and the target")
        return self


def flight_duration(spec: LuxoJump) -> float:
    """The given flight time, else 0.25 s, or over an obstacle at least 0.3 s and long enough for a
    parabola 6 cm above it (shorter flights over a box made IPOPT wander: the feet must leave and
    reach the floor within a few centimetres of its edges)."""
    if spec.durations.flight is not None:
        return spec.durations.flight
    if spec.obstacle is None:
        return 0.25
    return max(0.3, float(np.sqrt(8 * (spec.obstacle.height + 0.06) / 9.81)))


def phase_names(hops: int) -> list[str]:
    if hops == 1:
        return ["takeoff", "flight", "landing"]
    names = ["takeoff"]
    for k in range(1, hops + 1):
        names += [f"flight{k}", "landing" if k == hops else f"stance{k}"]
    return names


def problem_of(spec: LuxoJump) -> Problem:
    names = phase_names(spec.hops)
    d = {"takeoff": spec.durations.takeoff, "flight": flight_duration(spec), "stance": spec.durations.landing}
    durations = [d["takeoff"] if n == "takeoff" else d["flight"] if n.startswith("flight") else d["stance"]
                 for n in names]
    steps = _split(spec.steps, durations, names)
    phases = []
    for name, duration, n in zip(names, durations, steps, strict=True):
        contacts = [] if name.startswith("flight") else ["heel", "toe"]
        timing = {"min_duration": duration / 2, "max_duration": duration * 2} if spec.free_durations else \
            {"duration": duration}
        phases.append({"name": name, "contacts": contacts, "steps": n, **timing})
    at_rest = {k: 0.0 for k in STAND}
    constraints = [
        {"type": "pose", "name": "start", "at": "start", "q": {"base_x": 0.0, **STAND}, "v": at_rest},
        {"type": "pose", "name": "target", "at": "landing.start", "q": {"base_x": spec.target.x}, "elastic": True},
        {"type": "pose", "name": "end", "at": "end", "q": STAND, "v": at_rest},
        {"type": "torque_limits", "scale": spec.torque_scale, "elastic": True},
        {"type": "joint_limits", "limits": JOINT_RANGES},
        {"type": "ground_clearance", "bodies": ABOVE_FLOOR},
    ]
    if spec.obstacle is not None:
        x = spec.obstacle.x if spec.obstacle.x is not None else spec.target.x / 2
        half = spec.obstacle.width / 2
        constraints.append({"type": "obstacle", "x_min": x - half, "x_max": x + half, "height": spec.obstacle.height,
                            "bodies": ABOVE_FLOOR})
    objectives = [{"type": "torque_squared"}] + (
        [{"type": "duration", "weight": spec.time_weight}] if spec.free_durations else [])
    return Problem.model_validate({"model": load_model("luxo"), "mass_scales": {"base": spec.base_mass_scale},
                                   "phases": phases, "friction": spec.friction,
                                   "contact_margin": spec.contact_margin,
                                   "constraints": constraints, "objectives": objectives})


def _split(total: int, durations: list[float], names: list[str]) -> list[int]:
    """Steps per phase, in proportion to the durations, flights weighted 2.5 times (at least 4 each): the
    take-off's whip of the light head and the flight decide where the lamp lands, so they get the finer
    steps (with Hermite-Simpson, a replay of the flight lands within a millimetre with 24 of 56 steps or
    18 of 40, but a centimetre off with 16 of 56)."""
    weights = np.array([d * (2.5 if n.startswith("flight") else 1.0) for d, n in zip(durations, names, strict=True)])
    raw = weights / weights.sum() * total
    steps = np.maximum(4, np.floor(raw)).astype(int)
    for i in np.argsort(-(raw - np.floor(raw)))[: max(0, total - int(steps.sum()))]:
        steps[i] += 1
    return steps.tolist()


def initial_guess(spec: LuxoJump, problem: Problem) -> Guess:
    """Standing still on the floor, and in each flight the base on a parabola to the next landing spot."""
    starts = problem.nominal_times()
    t = np.linspace(0.0, starts[-1], 400)
    q = np.zeros((t.size, problem.model.nq))
    q[:, 3:] = [STAND["ankle"], STAND["knee"], STAND["neck"]]
    flights = [i for i, p in enumerate(problem.phases) if not p.contacts]
    apex = 0.0 if spec.obstacle is None else spec.obstacle.height + 0.03
    for k, i in enumerate(flights):
        t0, t1 = starts[i], starts[i + 1]
        s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
        x0, x1 = spec.target.x * k / len(flights), spec.target.x * (k + 1) / len(flights)
        q[:, 0] = np.where(t >= t0, x0 + (x1 - x0) * s, q[:, 0])
        inside = (t > t0) & (t < t1)
        height = np.maximum(0.5 * 9.81 * (t - t0) * (t1 - t), 4 * apex * s * (1 - s))
        q[:, 1] = np.where(inside, height, q[:, 1])
    return Guess(t, q)


def com_heights(solution: Solution) -> np.ndarray:
    figure = Figure.of(solution.problem.scaled_model())
    return np.asarray(figure.com_function().map(solution.t.size)(solution.q.T, solution.v.T)[0])[1]


def jump_validity(solution: Solution, target_x: float) -> dict[str, float]:
    names = [p.name for p in solution.problem.phases]
    landing = names.index("landing")
    i_land = int(np.flatnonzero(solution.phase == landing)[0])
    figures = {"landing_error_m": abs(float(solution.q[i_land, 0]) - target_x)}
    try:
        flight, q_end = resimulate_phase(solution, landing - 1)
        figures["resimulated_flight_landing_error_m"] = abs(float(flight.q[-1, 0]) - target_x)
        figures["resimulated_flight_base_error_m"] = float(np.linalg.norm(flight.q[-1, :2] - q_end[:2]))
        whole = resimulate(solution)
        figures["resimulated_motion_end_error_m"] = abs(float(whole.q[-1, 0]) - target_x)
    except (ValueError, RuntimeError):  # a failed solve's last iterate may not be simulable; say nothing
        pass
    heights = com_heights(solution)
    before = solution.phase == 0
    figures["com_dip_before_takeoff_m"] = float(heights[0] - np.min(heights[before]))
    return figures


def prepare(spec: LuxoJump) -> None:
    """Build the transcription and IPOPT for this jump's structure (target and limits are values), and the
    rollouts its validity check re-simulates with."""
    problem = problem_of(spec)
    engine.prepare(problem, spec.transcription, "ipopt", spec.max_iterations)
    prepare_resimulation(problem.model)  # a model with other mass factors is replayed uncompiled


def solve_jump(spec: LuxoJump, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
               warm_start: engine.WarmStart | None = None) -> tuple[Solution, Motion]:
    """The solved problem and its Motion (with the obstacle as a scene body, and the target as a handle)."""
    problem = problem_of(spec)
    solution = engine.solve(problem, transcription=spec.transcription, guess=initial_guess(spec, problem),
                            warm_start=warm_start, max_iterations=spec.max_iterations, report=report,
                            should_stop=should_stop)
    extra = {}
    handles = [Handle(name="target", label="target", position=[spec.target.x, 0.0, 0.0], bind={"x": "target.x"})]
    if spec.obstacle is not None:
        x = spec.obstacle.x if spec.obstacle.x is not None else spec.target.x / 2
        box = Geometry(type="box", size=[spec.obstacle.width, spec.obstacle.height, 0.3],
                       position=(0.0, spec.obstacle.height / 2, 0.0), color="#a0522d")
        extra["obstacle"] = (BodyDisplay(name="obstacle", geometry=[box]), [x, 0.0, 0.0])
        # the box's top centre: dragged along the floor it moves the box, up and down it sets the height
        handles.append(Handle(name="obstacle", label="obstacle", position=[x, spec.obstacle.height, 0.0],
                              bind={"x": "obstacle.x", "y": "obstacle.height"}))
    motion = solution_motion(solution, kind="jump", validity=jump_validity(solution, spec.target.x),
                             extra_bodies=extra, handles=handles)
    return solution, motion

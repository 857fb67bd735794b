"""Behaviours over the learned skills: a script of swims and turns, seek a point around obstacles, follow
a path of waypoints. A supervisor looks at what the fish senses every `interval` seconds and picks
the next interval's skill (Tu & Terzopoulos's behaviour layer, reduced to steering in the horizontal
plane).

Sensing: the fish's position (centre of mass), heading (its long axis, averaged over the last
interval: the body swings with every tail beat), and its field of view: obstacles (spheres) whose
nearest point is within `view_distance` and within `view_angle` of the heading. Steering: a turn rate
proportional to the bearing of the goal (`turn(speed, rate)`), saturated at the learned turn and
smoothed over `smoothing` seconds (a turn bias that jumps every interval beats against the tail and
costs the stroke its thrust); an obstacle in view ahead on a collision course makes the fish turn away
from it at full rate until it is out of the way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from physanim.control.fish.skills import FishSkills
from physanim.control.fish.trial import Swim, centre_of_mass, direction, heading, swim
from physanim.models.components import components
from physanim.progress import Progress, ReportFn, StopFn, never_stop, no_report

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
Point = components("xyz")
GAIN = 1.5  # rad/s of turn per rad of bearing


class Obstacle(BaseModel):
    model_config = _STRICT

    centre: Point = Field(description="m")
    radius: float = Field(gt=0.0, le=100.0, description="m")


class Seek(BaseModel):
    model_config = _STRICT

    mode: Literal["seek"] = "seek"
    target: Point = Field(description="the point to reach (m); only its x and z are steered for")
    speed: float | None = Field(default=None, gt=0.0, le=10.0, description="cruising speed (m/s); default: the "
                                                                           "fastest learned")
    reach: float = Field(default=0.5, gt=0.0, le=100.0, description="reached within this distance (m)")
    obstacles: list[Obstacle] = Field(default_factory=list, max_length=64)


class FollowPath(BaseModel):
    model_config = _STRICT

    mode: Literal["path"] = "path"
    waypoints: list[Point] = Field(min_length=1, max_length=256, description="visited in order (m)")
    speed: float | None = Field(default=None, gt=0.0, le=10.0, description="m/s; default: the fastest learned")
    reach: float = Field(default=0.4, gt=0.0, le=100.0, description="a waypoint counts within this distance (m)")
    obstacles: list[Obstacle] = Field(default_factory=list, max_length=64)


class ScriptStep(BaseModel):
    model_config = _STRICT

    skill: Literal["swim", "turn"]
    speed: float = Field(gt=0.0, le=10.0, description="m/s")
    angle: float | None = Field(default=None, ge=-360.0, le=360.0, description="turn: degrees, positive left")
    duration: float | None = Field(default=None, gt=0.0, le=600.0, description="swim: seconds")


class Script(BaseModel):
    model_config = _STRICT

    mode: Literal["script"] = "script"
    steps: list[ScriptStep] = Field(min_length=1, max_length=256)


Behaviour = Seek | FollowPath | Script


@dataclass
class Decision:
    time: float
    skill: str  # "swim" | "turn"
    speed: float
    rate: float  # commanded turn rate (rad/s)
    why: str  # "target" | "waypoint 2" | "obstacle 0" | "script 1"


@dataclass
class Behaved:
    run: Swim
    decisions: list[Decision] = field(default_factory=list)
    reached: list[float] = field(default_factory=list)  # times a target or waypoint was reached
    done: bool = False


@dataclass
class Supervisor:
    skills: FishSkills
    behaviour: Behaviour
    interval: float = 0.1
    view_distance: float = 2.0
    view_angle: float = np.radians(60.0)
    smoothing: float = 0.5  # s: time constant of the commanded turn rate
    goal: int = 0  # the waypoint (or target) it heads for
    script_left: float | None = None  # the current script step's remaining seconds or radians
    rate: float = 0.0  # the smoothed turn command (rad/s)
    lookahead: float = 1.0  # m: how far along a path it aims
    start: np.ndarray | None = None  # where a path starts (the fish's first position)

    def smooth(self, decision: Decision) -> Decision:
        """The decision with its turn rate passed through the first-order filter (scripts turn at once)."""
        if decision.why.startswith("script"):
            self.rate = decision.rate
            return decision
        self.rate += min(1.0, self.interval / self.smoothing) * (decision.rate - self.rate)
        return Decision(decision.time, decision.skill, decision.speed, self.rate, decision.why)

    def cruise(self) -> float:
        speed = getattr(self.behaviour, "speed", None)
        return self.skills.speeds[-1] if speed is None else float(speed)

    def goals(self) -> list[np.ndarray]:
        if isinstance(self.behaviour, Seek):
            return [np.asarray(self.behaviour.target, dtype=float)]
        if isinstance(self.behaviour, FollowPath):
            return [np.asarray(p, dtype=float) for p in self.behaviour.waypoints]
        return []

    def avoid(self, at: np.ndarray, yaw: float, aim: float) -> tuple[float, int] | None:
        """When an obstacle in view blocks the way to the bearing `aim` (rad, from the heading), the bearing of
        the nearer edge of the nearest such obstacle, widened by half a body length, and its index; else None."""
        ahead, left = direction(yaw), np.cross([0.0, 1.0, 0.0], direction(yaw))
        margin = 0.5 * self.skills.trial.resolved.length
        nearest = None
        for k, ob in enumerate(getattr(self.behaviour, "obstacles", [])):
            d = np.asarray(ob.centre, dtype=float) - at
            d[1] = 0.0
            centre = float(np.linalg.norm(d))
            if centre - ob.radius > self.view_distance or d @ ahead <= 0:
                continue
            bearing = float(np.arctan2(d @ left, d @ ahead))
            if abs(bearing) > self.view_angle:
                continue
            half = float(np.arcsin(min(1.0, (ob.radius + margin) / max(centre, 1e-9))))
            if abs(_wrap(aim - bearing)) >= half:
                continue  # the way to the goal passes beside it
            edge = bearing + half if _wrap(aim - bearing) >= 0 else bearing - half
            if nearest is None or centre < nearest[0]:
                nearest = (centre, edge, k)
        return None if nearest is None else (nearest[1], nearest[2])

    def aim(self, at: np.ndarray) -> tuple[np.ndarray, str] | None:
        """The point to steer for and why, advancing past reached goals; None when the last one is reached."""
        goals = self.goals()
        if isinstance(self.behaviour, Seek):
            d = goals[0] - at
            d[1] = 0.0
            if np.linalg.norm(d) <= self.behaviour.reach:
                self.goal = 1
                return None
            return goals[0], "target"
        # a path: pure pursuit of a point `lookahead` along the polyline ahead of the fish's projection on it
        if self.start is None:
            self.start = at.copy()
        line = [self.start, *goals]
        while self.goal < len(goals):
            a, b = line[self.goal], line[self.goal + 1]
            ab = (b - a) * np.array([1.0, 0.0, 1.0])
            s = float(((at - a) * np.array([1.0, 0.0, 1.0])) @ ab / max(float(ab @ ab), 1e-12))
            far = np.linalg.norm((b - at) * np.array([1.0, 0.0, 1.0]))
            if s < 1.0 and far > self.behaviour.reach:
                break
            self.goal += 1
        if self.goal >= len(goals):
            return None
        a, b = line[self.goal], line[self.goal + 1]
        ab = b - a
        s = float(np.clip(((at - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0))
        point, left, k = a + s * ab, self.lookahead, self.goal
        while k < len(goals):
            seg_end = line[k + 1]
            step = float(np.linalg.norm((seg_end - point) * np.array([1.0, 0.0, 1.0])))
            if step >= left or k == len(goals) - 1:
                point = point + (seg_end - point) * min(1.0, left / max(step, 1e-12))
                break
            left, point, k = left - step, seg_end, k + 1
        return point, f"waypoint {self.goal}"

    def decide(self, t: float, at: np.ndarray, yaw: float, turned: float) -> Decision | None:
        """The next interval's skill, or None when the behaviour is done."""
        if isinstance(self.behaviour, Script):
            return self._script(t, turned)
        aimed = self.aim(at)
        if aimed is None:
            return None
        point, why = aimed
        d = point - at
        bearing = _wrap(float(np.arctan2(-d[2], d[0])) - yaw)
        dodge = self.avoid(at, yaw, bearing)
        if dodge is not None:
            bearing, why = dodge[0], f"obstacle {dodge[1]}"
        return Decision(t, "turn", self.cruise(), GAIN * bearing, why)

    def _script(self, t: float, turned: float) -> Decision | None:
        steps = self.behaviour.steps
        while self.goal < len(steps):
            step = steps[self.goal]
            if self.script_left is None:
                self.script_left = (step.duration or 0.0) if step.skill == "swim" else np.radians(step.angle or 0.0)
            if step.skill == "swim":
                if self.script_left > 1e-9:
                    self.script_left -= self.interval
                    return Decision(t, "swim", step.speed, 0.0, f"script {self.goal}")
            else:
                self.script_left -= turned
                if self.script_left * np.sign(step.angle or 1.0) > 0:
                    rate = self.skills.turn_rate(step.speed, float(np.sign(step.angle)))
                    return Decision(t, "turn", step.speed, float(rate), f"script {self.goal}")
            self.goal, self.script_left = self.goal + 1, None
        return None


def behave(skills: FishSkills, behaviour: Behaviour, duration: float, *, interval: float = 0.1,
           report: ReportFn = no_report, should_stop: StopFn = never_stop) -> Behaved:
    """Run the behaviour for at most `duration` seconds: a seek ends when its target is reached, a path at
    its last waypoint, a script when its steps are done."""
    trial = skills.trial
    body = trial.resolved
    sup = Supervisor(skills, behaviour, interval=interval, view_distance=4.0 * body.length, lookahead=body.length)
    run = swim(trial, skills.swim(skills.speeds[0]), trial.dt)  # one step: the start, in the run's form
    xs, us = [run.x[:1]], []
    x, phase, t, last_yaw = run.x[0], 0.0, 0.0, None
    recent = run.x[:1]  # the states of the last interval (the heading is their mean)
    out = Behaved(run)
    while t < duration - 1e-9:
        if should_stop():
            out.run = Swim(np.vstack(xs), np.vstack(us) if us else np.zeros((0, len(body.muscles))),
                           trial.dt, "cancelled", f"stopped at t = {t:.2f} s", phase)
            return out
        at = centre_of_mass(body, x[None])[0]
        yaw = float(np.mean(heading(body, recent[::10])))
        turned = 0.0 if last_yaw is None else (yaw - last_yaw + np.pi) % (2 * np.pi) - np.pi
        last_yaw = yaw
        before = sup.goal
        decision = None if out.done else sup.decide(t, at, yaw, turned)
        if sup.goal > before and not isinstance(behaviour, Script):
            out.reached += [t] * (sup.goal - before)
        if decision is None:
            out.done = True
            break
        decision = sup.smooth(decision)
        controller = skills.turn(decision.speed, decision.rate) if decision.skill == "turn" else \
            skills.swim(decision.speed)
        out.decisions.append(decision)
        span = min(interval, duration - t)
        part = swim(trial, controller, span, x0=x, phase=phase)
        xs.append(part.x[1:])
        us.append(part.u)
        if part.status != "succeeded":
            out.run = Swim(np.vstack(xs), np.vstack(us), trial.dt, part.status, part.message, part.phase)
            return out
        x, phase, t, recent = part.x[-1], part.phase, t + (len(part.x) - 1) * trial.dt, part.x
        report(Progress(iteration=len(out.decisions), message=f"t = {t:.1f} s of {duration:g} s"))
    said = f"done at t = {t:.1f} s" if out.done else f"not done after {duration:g} s"
    out.run = Swim(np.vstack(xs), np.vstack(us) if us else np.zeros((0, len(body.muscles))), trial.dt, "succeeded",
                   said, phase)
    return out


def _wrap(angle: float) -> float:
    return (angle + np.pi) % (2 * np.pi) - np.pi


def path_error(points: np.ndarray, start: np.ndarray, waypoints: list[Point]) -> np.ndarray:
    """Distance in the horizontal plane from each point to the polyline start -> waypoints."""
    line = np.vstack([start, np.asarray(waypoints, dtype=float)])[:, [0, 2]]
    p = np.asarray(points)[:, [0, 2]]
    best = np.full(len(p), np.inf)
    for a, b in zip(line[:-1], line[1:], strict=True):
        ab = b - a
        s = np.clip(((p - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(p - (a + s[:, None] * ab), axis=1))
    return best

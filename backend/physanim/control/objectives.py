"""Task objectives over a rollout: what a tuned controller should achieve, as a weighted sum to minimize.

One vocabulary for every tuned thing (a creature's gait, a control graph, a tracking scene): each
term reads a recorded rollout, the states Z (one row after each step), the outputs Y (one row at the
start of each step: applied torques, centre of mass, heading, tracking errors) and their Layout.
Terms measure from `after` seconds on, so a start-up transient does not count, up to the end. A
term given a `coordinate` measures that coordinate; without one it measures the centre of mass
(along the heading, for distance and speed), so "speed" means the same for a swimmer and a biped.
"""

from __future__ import annotations

from typing import Literal

import casadi as ca
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from physanim.models.components import components

Point = components("xyz")

TermKind = Literal["distance", "speed", "turn_rate", "heading", "effort", "tracking", "upright", "reach", "height"]
DIVERGED = 1e30  # the objective of a rollout that did not finish: the worst candidate
SYMBOLIC_KINDS = ("distance", "speed", "turn_rate", "effort", "reach", "upright")  # what shooting differentiates


class ObjectiveTerm(BaseModel):
    """One term. distance: minus the travel (m) of `coordinate`, or of the centre of mass along the initial
    heading; speed: (mean rate of `coordinate`, or forward speed of the centre of mass, - value)^2
    ((m/s)^2); turn_rate: (heading rate - value)^2 ((rad/s)^2); heading: (final heading - value)^2
    (rad^2); effort: mean squared applied torque (N^2 m^2); tracking: mean squared tracking error of
    `object` (or the sum over every tracked object; m^2 or rad^2); upright: mean squared deviation of
    `coordinate` from value; reach: squared distance of the centre of mass from `target` at the end
    (m^2); height: mean squared shortfall of `coordinate` (or the centre of mass's height) below value
    (m^2), 0 while it stays above, so a fall costs."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    type: TermKind
    weight: float = Field(default=1.0, ge=-1e6, le=1e6, description="multiplies the term (dimension: 1/term)")
    value: float = Field(default=0.0, ge=-1e3, le=1e3, description="speed: m/s; turn_rate: rad/s; heading: rad; "
                                                                   "upright, height: the coordinate's (m or rad)")
    target: Point | None = Field(default=None, description="reach: point in the world (m)")
    coordinate: str | None = Field(default=None, max_length=200, description="distance, speed, upright, height: "
                                   "a coordinate of the model, e.g. 'base_x' (upright needs one)")
    object: str | None = Field(default=None, max_length=200, description="tracking: the tracked object's name; "
                                                                         "default every tracked object")
    after: float = Field(default=0.0, ge=0.0, le=1e3, description="measure from this time on (s)")

    @model_validator(mode="after")
    def _complete(self) -> ObjectiveTerm:
        if self.type == "upright" and not self.coordinate:
            raise ValueError("an upright term needs a coordinate (the one that should stay at value)")
        if self.type == "reach" and self.target is None:
            raise ValueError("a reach term needs a target [x, y, z] (m)")
        if self.coordinate and self.type not in ("distance", "speed", "upright", "height"):
            raise ValueError(f"a {self.type} term takes no coordinate")
        if self.object and self.type != "tracking":
            raise ValueError(f"a {self.type} term takes no object (only tracking does)")
        return self


class Layout(BaseModel):
    """Where things are in a rollout's arrays (filled by the task that builds the loop)."""

    dt: float
    y: dict[str, tuple[int, int]]  # output name -> (start, stop) in Y
    coordinates: dict[str, int]  # coordinate name -> column of Z


def needs(term: ObjectiveTerm) -> list[str]:
    """The outputs a term reads (besides Z's coordinates)."""
    if term.type == "effort":
        return ["torque"]
    if term.type == "tracking":
        return [f"error:{term.object}"] if term.object else ["error:*"]
    if term.coordinate:
        return []
    if term.type in ("distance", "speed"):
        return ["com", "heading"]
    return ["heading"] if term.type in ("turn_rate", "heading") else ["com"]


def check_terms(terms: list[ObjectiveTerm], coordinates: list[str], outputs: list[str], what: str) -> None:
    """Every term measurable on a rollout that records these coordinates (Z) and outputs (Y), or a
    ValueError naming the term and what it lacks."""
    tracked = sorted(name[6:] for name in outputs if name.startswith("error:"))
    for k, t in enumerate(terms):
        if t.coordinate and t.coordinate not in coordinates:
            raise ValueError(f"objective term {k}: {t.coordinate!r} is not a coordinate of {what}; known: "
                             f"{', '.join(coordinates)}")
        for need in needs(t):
            if need.startswith("error:"):
                if not tracked:
                    raise ValueError(f"objective term {k} (tracking): {what} tracks nothing (a tracking term "
                                     "needs a tracking task)")
                if t.object and t.object not in tracked:
                    raise ValueError(f"objective term {k} (tracking): {what} has no tracked object {t.object!r}; "
                                     f"tracked: {', '.join(tracked)}")
            elif need not in outputs:
                measured = {"com": "the centre of mass", "heading": "a heading", "torque": "actuators"}[need]
                raise ValueError(f"objective term {k} ({t.type}): {what} does not record {measured}"
                                 + ("; give a coordinate" if t.type in ("distance", "speed", "height") else ""))


def evaluate_terms(terms: list[ObjectiveTerm], layout: Layout, Y: np.ndarray, Z: np.ndarray) -> float:
    """The objective of one rollout (Y: outputs at the start of each step, Z: states after each step)."""
    value = float(sum(term.weight * _term(term, layout, Y, Z) for term in terms))
    return value if np.isfinite(value) else DIVERGED


def term_values(terms: list[ObjectiveTerm], layout: Layout, Y: np.ndarray, Z: np.ndarray) -> dict[str, float]:
    return {f"{k}:{t.type}": _term(t, layout, Y, Z) for k, t in enumerate(terms)}


def _y(layout: Layout, Y: np.ndarray, name: str) -> np.ndarray:
    start, stop = layout.y[name]
    return Y[:, start:stop]


def _window(term: ObjectiveTerm, layout: Layout, n: int) -> tuple[int, float]:
    first = max(0, min(int(round(term.after / layout.dt)), n - 2))
    return first, max(n - 1 - first, 1) * layout.dt


def _errors(term: ObjectiveTerm, layout: Layout, Y: np.ndarray) -> np.ndarray:
    names = [f"error:{term.object}"] if term.object else [n for n in layout.y if n.startswith("error:")]
    return np.sum([_y(layout, Y, name)[:, 0] ** 2 for name in names], axis=0)


def _term(term: ObjectiveTerm, layout: Layout, Y: np.ndarray, Z: np.ndarray) -> float:
    n = Y.shape[0]
    first, span = _window(term, layout, n)
    if term.type == "effort":
        return float(np.mean(np.sum(_y(layout, Y, "torque")[first:] ** 2, axis=1)))
    if term.type == "tracking":
        return float(np.mean(_errors(term, layout, Y)[first:]))
    if term.coordinate:
        x = Z[first:, layout.coordinates[term.coordinate]]
        if term.type == "upright":
            return float(np.mean((x - term.value) ** 2))
        if term.type == "height":
            return float(np.mean(np.minimum(x - term.value, 0.0) ** 2))
        if term.type == "distance":
            return float(-(x[-1] - x[0]))
        return float(((x[-1] - x[0]) / span - term.value) ** 2)  # speed
    if term.type in ("turn_rate", "heading"):
        heading = _y(layout, Y, "heading")[:, 0]
        if term.type == "heading":
            return float((heading[-1] - term.value) ** 2)
        return float(((heading[-1] - heading[first]) / span - term.value) ** 2)
    com = _y(layout, Y, "com")
    if term.type == "reach":
        return float(np.sum((com[-1] - np.asarray(term.target or (0.0, 0.0, 0.0))) ** 2))
    if term.type == "height":
        return float(np.mean(np.minimum(com[first:, 1] - term.value, 0.0) ** 2))
    heading = _y(layout, Y, "heading")[:, 0]
    if term.type == "distance":
        h0 = heading[0]
        return -float(np.dot(com[-1] - com[first], [np.cos(h0), np.sin(h0), 0.0]))
    return (forward_speed(com[first:], heading[first:], layout.dt) - term.value) ** 2


def forward_speed(com: np.ndarray, heading: np.ndarray, dt: float) -> float:
    """Mean velocity of the centre of mass along the heading (m/s): the speed of a swimmer on a
    straight or a curved course alike."""
    velocity = np.diff(com[:, :2], axis=0) / dt
    mid = 0.5 * (heading[1:] + heading[:-1])
    return float(np.mean(velocity[:, 0] * np.cos(mid) + velocity[:, 1] * np.sin(mid)))


def check_symbolic(terms: list[ObjectiveTerm]) -> None:
    """The terms symbolic_objective writes, or a ValueError naming the first it does not."""
    for k, term in enumerate(terms):
        if term.type not in SYMBOLIC_KINDS or term.coordinate and term.type != "upright":
            raise ValueError(f"objective term {k}: shooting cannot differentiate a {term.type} term"
                             + (" of a coordinate" if term.coordinate else "") + "; use method 'cma'")


def symbolic_objective(terms: list[ObjectiveTerm], layout: Layout, Y: ca.MX, Z: ca.MX) -> ca.MX:
    """The same objective on symbols (for gradients): Y is ny x N and Z is nz x N (one column per step).
    Shooting differentiates the centre-of-mass terms, effort and upright (SYMBOLIC_KINDS)."""
    check_symbolic(terms)
    n = Y.shape[1]

    def y(name: str) -> ca.MX:
        start, stop = layout.y[name]
        return Y[start:stop, :]

    total = 0
    for term in terms:
        first, span = _window(term, layout, n)
        if term.type == "effort":
            value = ca.sum1(ca.sum2(y("torque")[:, first:] ** 2)) / (n - first)
        elif term.type == "upright":
            value = ca.sumsqr(Z[layout.coordinates[term.coordinate or ""], first:] - term.value) / (n - first)
        else:
            com, heading = y("com"), y("heading") if term.type != "reach" else None
            if term.type == "reach":
                value = ca.sumsqr(com[:, n - 1] - ca.DM(term.target or (0.0, 0.0, 0.0)))
            elif term.type == "turn_rate":
                value = ((heading[n - 1] - heading[first]) / span - term.value) ** 2
            elif term.type == "distance":
                d = com[:, n - 1] - com[:, first]
                value = -(d[0] * ca.cos(heading[0]) + d[1] * ca.sin(heading[0]))
            else:
                velocity = (com[:2, first + 1:] - com[:2, first:n - 1]) / layout.dt
                mid = 0.5 * (heading[first + 1:] + heading[first:n - 1])
                forward = ca.sum2(velocity[0, :] * ca.cos(mid) + velocity[1, :] * ca.sin(mid)) / (n - 1 - first)
                value = (forward - term.value) ** 2
        total = total + term.weight * value
    return total

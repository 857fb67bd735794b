"""Task objectives over a rollout: what a tuned controller should achieve, as a weighted sum to minimize.

Each term reads the recorded rollout: the states Z, the outputs Y (applied torques, centre of
mass, heading) and their layout. Terms measure from `after` seconds on, so a start-up
transient does not count, up to the end of the rollout.
"""

from __future__ import annotations

from typing import Literal

import casadi as ca
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

TermKind = Literal["distance", "speed", "turn_rate", "effort", "reach", "upright"]


class ObjectiveTerm(BaseModel):
    """One term. distance: minus the displacement of the centre of mass along the initial heading (m);
    speed: (forward speed - value)^2 ((m/s)^2); turn_rate: (heading rate - value)^2 ((rad/s)^2);
    effort: mean squared applied torque (N^2 m^2); reach: squared distance of the centre of mass
    from `target` at the end (m^2); upright: mean squared deviation of `coordinate` from value."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    type: TermKind
    weight: float = Field(default=1.0, ge=-1e6, le=1e6, description="multiplies the term (dimension: 1/term)")
    value: float = Field(default=0.0, ge=-1e3, le=1e3,
                         description="speed: m/s; turn_rate: rad/s; upright: the coordinate's upright value")
    target: tuple[float, float, float] | None = Field(default=None, description="reach: point in the world (m)")
    coordinate: str | None = Field(default=None, description="upright: the coordinate that should stay at value")
    after: float = Field(default=0.0, ge=0.0, le=1e3, description="measure from this time on (s)")


class Layout(BaseModel):
    """Where things are in a rollout's arrays (filled by the task that builds the loop)."""

    dt: float
    y: dict[str, tuple[int, int]]  # output name -> (start, stop) in Y
    coordinates: dict[str, int]  # coordinate name -> column of Z


def evaluate_terms(terms: list[ObjectiveTerm], layout: Layout, Y: np.ndarray, Z: np.ndarray) -> float:
    """The objective of one rollout (Y: outputs at the start of each step, Z: states after each step)."""
    return float(sum(term.weight * _term(term, layout, Y, Z) for term in terms))


def term_values(terms: list[ObjectiveTerm], layout: Layout, Y: np.ndarray, Z: np.ndarray) -> dict[str, float]:
    return {f"{k}:{t.type}": _term(t, layout, Y, Z) for k, t in enumerate(terms)}


def _y(layout: Layout, Y: np.ndarray, name: str) -> np.ndarray:
    start, stop = layout.y[name]
    return Y[:, start:stop]


def _window(term: ObjectiveTerm, layout: Layout, n: int) -> tuple[int, float]:
    first = min(int(round(term.after / layout.dt)), n - 2)
    return first, (n - 1 - first) * layout.dt


def _term(term: ObjectiveTerm, layout: Layout, Y: np.ndarray, Z: np.ndarray) -> float:
    n = Y.shape[0]
    first, span = _window(term, layout, n)
    if term.type == "effort":
        return float(np.mean(np.sum(_y(layout, Y, "torque")[first:] ** 2, axis=1)))
    if term.type == "upright":
        return float(np.mean((Z[first:, layout.coordinates[term.coordinate or ""]] - term.value) ** 2))
    com = _y(layout, Y, "com")
    if term.type == "reach":
        return float(np.sum((com[-1] - np.asarray(term.target or (0.0, 0.0, 0.0))) ** 2))
    heading = _y(layout, Y, "heading")[:, 0]
    if term.type == "turn_rate":
        return ((heading[-1] - heading[first]) / span - term.value) ** 2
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


def symbolic_objective(terms: list[ObjectiveTerm], layout: Layout, Y: ca.MX, Z: ca.MX) -> ca.MX:
    """The same objective on symbols (for gradients): Y is ny x N and Z is nz x N (one column per step)."""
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

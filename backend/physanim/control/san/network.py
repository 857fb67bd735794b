"""A sensor-actuator network as data, and the function of one node.

Nodes: the creature's sensors (0 or 1, read from the state), `hidden` nodes, and one actuator node per
servo. Every non-sensor node i listens to every node j (fully connected, as in the paper, itself
included) through a weight w_ij in [-2, 2]; rows of `weights` are the hidden nodes then the actuator
nodes, columns the sensors, then the hidden nodes, then the actuator nodes.

The node function, at every control step (the simulation's step, dt):
- sum    s_i = sum_j w_ij y_j        (y: the sensors now, the other nodes' outputs of the last step)
- switch b_i = 1 when s_i > theta_i + eta, 0 when s_i < theta_i - eta, unchanged in between
            (a threshold theta_i with hysteresis eta, the network's);
- delay  the output y_i follows b_i once b_i has differed from it for the node's delay d_i (an
            inertial delay, a relay with a timer: a change shorter than d_i never reaches the output).
Delays lie in [0.05, 1] s (shorter ones let a network buzz its creature across the floor at tens of
hertz instead of stepping). A node with a negative weight onto itself is an oscillator of period about
2 d_i; loops through sensors are reflexes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from physanim.models.checks import FieldErrors

WEIGHT_RANGE = (-2.0, 2.0)  # the paper's
THRESHOLD_RANGE = (-2.0, 2.0)
DELAY_RANGE = (0.05, 1.0)  # s: at most a 10 Hz oscillation through one node, not a buzz
HYSTERESIS_RANGE = (0.0, 2.0)  # the half-width of a threshold's band
MAX_SAID = 5  # entries out of range named per field (a document with dozens says the first few, and how many)


class Network(BaseModel):
    """The numbers of a network for a creature of S sensors and A servos (its rows: hidden + A, columns:
    S + hidden + A)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    hidden: int = Field(ge=0, le=16, description="hidden nodes")
    weights: list[list[float]] = Field(min_length=1, max_length=48, description="rows: hidden then actuator "
                                       "nodes; columns: sensors, hidden, actuator nodes; each in [-2, 2]")
    thresholds: list[float] = Field(min_length=1, max_length=48, description="per row (node)")
    delays: list[float] = Field(min_length=1, max_length=48, description="per row (node), s")
    hysteresis: float = Field(default=0.1, ge=HYSTERESIS_RANGE[0], le=HYSTERESIS_RANGE[1],
                              description="half-width of each threshold's band")
    nodes: list[str] | None = Field(default=None, max_length=64, description="the nodes' names (sensors, hidden "
                                    "h1.., servoed joints), as a found network states them; checked if given")

    @model_validator(mode="after")
    def _in_range(self) -> Network:
        """Every number within its range, each error at its entry (`weights.4.0`: row 4, column 0)."""
        errors = FieldErrors()
        for name, (lo, hi), unit in (("weights", WEIGHT_RANGE, ""), ("thresholds", THRESHOLD_RANGE, ""),
                                     ("delays", DELAY_RANGE, " s")):
            values = getattr(self, name)
            cells = ([((i, j), w) for i, row in enumerate(values) for j, w in enumerate(row)] if name == "weights"
                     else [((i,), v) for i, v in enumerate(values)])
            bad = [(at, v) for at, v in cells if not lo <= v <= hi]
            for at, v in bad[:MAX_SAID]:
                errors.add((name, *at), v, "out_of_range", f"{name} lie in [{lo:g}, {hi:g}]{unit}, got {v:g}"
                           + (f" ({len(bad)} entries out of range)" if len(bad) > MAX_SAID and at == bad[0][0] else ""))
        errors.raise_if_any("Network")
        return self

    def misfits(self, sensors: list[str], servos: list[str]) -> list[tuple[tuple[str | int, ...], Any, str]]:
        """Where this network does not fit a creature with these sensors and servos: (field, value, why)."""
        out: list[tuple[tuple[str | int, ...], Any, str]] = []
        rows, cols = self.hidden + len(servos), len(sensors) + self.hidden + len(servos)
        if len(self.weights) != rows:
            out.append((("weights",), len(self.weights), f"{len(self.weights)} rows for {self.hidden} hidden + "
                        f"{len(servos)} actuator nodes: a network of this creature has {rows}"))
        for i, row in enumerate(self.weights):
            if len(row) != cols:
                out.append((("weights", i), len(row), f"{len(row)} columns for {len(sensors)} sensors + {self.hidden} "
                            f"hidden + {len(servos)} actuator nodes: a row has {cols}"))
                break
        for name in ("thresholds", "delays"):
            if len(getattr(self, name)) != rows:
                out.append(((name,), len(getattr(self, name)), f"{len(getattr(self, name))} values for {rows} nodes "
                            "(hidden, then actuator)"))
        expected = node_names(sensors, self.hidden, servos)
        if self.nodes is not None and self.nodes != expected:
            out.append((("nodes",), self.nodes, f"this creature's nodes are {expected} (sensors, hidden, actuators)"))
        return out


def node_names(sensors: list[str], hidden: int, servos: list[str]) -> list[str]:
    """Every node's name: the sensors', h1..hN, the servoed joints'."""
    return [*sensors, *(f"h{k + 1}" for k in range(hidden)), *servos]


@dataclass(frozen=True)
class Layout:
    """Where a network's numbers sit in the flat parameter vector the compiled step takes."""

    sensors: int
    hidden: int
    servos: int

    @property
    def rows(self) -> int:
        return self.hidden + self.servos

    @property
    def cols(self) -> int:
        return self.sensors + self.hidden + self.servos

    @property
    def size(self) -> int:
        return self.rows * self.cols + 2 * self.rows + 1

    def pack(self, network: Network) -> np.ndarray:
        """[weights row by row; thresholds; delays; hysteresis]."""
        return np.concatenate([np.asarray(network.weights, dtype=float).ravel(), network.thresholds, network.delays,
                               [network.hysteresis]])

    def unpack(self, p: np.ndarray) -> Network:
        n = self.rows * self.cols
        return Network(hidden=self.hidden, weights=np.asarray(p[:n]).reshape(self.rows, self.cols).tolist(),
                       thresholds=list(map(float, p[n:n + self.rows])),
                       delays=list(map(float, p[n + self.rows:n + 2 * self.rows])), hysteresis=float(p[-1]))

    def bounds(self, hysteresis: float) -> tuple[np.ndarray, np.ndarray]:
        """What a search may vary, entry by entry (the hysteresis stays as given)."""
        n = self.rows * self.cols
        lower = np.concatenate([np.full(n, WEIGHT_RANGE[0]), np.full(self.rows, THRESHOLD_RANGE[0]),
                                np.full(self.rows, DELAY_RANGE[0]), [hysteresis]])
        upper = np.concatenate([np.full(n, WEIGHT_RANGE[1]), np.full(self.rows, THRESHOLD_RANGE[1]),
                                np.full(self.rows, DELAY_RANGE[1]), [hysteresis]])
        return lower, upper


def node_step(s: Any, y: Any, b: Any, timer: Any, theta: Any, delay: Any, eta: Any, dt: Any) -> tuple[Any, Any, Any]:
    """One step of the node function: the sums s -> the new (y, b, timer). Written in arithmetic on
    comparisons, so the same code runs on numpy arrays (a test's hand-made inputs) and on CasADi symbols (the
    compiled step)."""
    up, down = s > theta + eta, s < theta - eta
    b = up + (1 - up - down) * b  # 1 above the band, 0 below it, kept inside it
    differs = b != y
    timer = differs * (timer + dt)
    switch = differs * (timer >= delay - 1e-9)
    return y + switch * (b - y), b, (1 - switch) * timer

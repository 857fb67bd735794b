"""Given motions (clips) as the transition task reads them: a model's coordinates sampled over time,
made continuous by a cubic spline through the samples (q, v and a at any time inside), and what
touches the ground in them.

A clip made by a simulation on the soft ground (a SIMBICON walk) has its stance feet a few
millimetres in the floor, tilted and still moving by mm/s; one made by inverse dynamics or a
spacetime solve has them at height 0 and at rest. `ground_contacts` accepts both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from physanim.dynamics.figure import Figure

IN_CONTACT_M = 0.01  # a point this close to y = 0 ...
NEAR_LOWEST_M = 0.005  # ... and this close to the clip's lowest point touches the ground


@dataclass(frozen=True)
class Clip:
    """Coordinates (N, nq) of a model at increasing times (N, s)."""

    times: np.ndarray
    q: np.ndarray

    def __post_init__(self) -> None:
        if self.times.ndim != 1 or self.times.size < 4 or np.any(np.diff(self.times) <= 0):
            raise ValueError("a clip needs at least 4 samples at strictly increasing times")

    @property
    def start(self) -> float:
        return float(self.times[0])

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def _spline(self) -> CubicSpline:
        return CubicSpline(self.times, self.q, axis=0)

    def state(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, v, a at times inside the clip (clamped to its ends)."""
        s, tt = self._spline(), np.clip(t, self.start, self.end)
        return s(tt), s(tt, 1), s(tt, 2)


def contact_heights(figure: Figure, q: np.ndarray) -> np.ndarray:
    """Every contact point's height (m) at q."""
    position = np.asarray(figure.contact_function()(q, np.zeros(figure.nv))[0])
    return position[1] if position.ndim == 2 else position.reshape(3, -1)[1]


def ground_contacts(figure: Figure, q: np.ndarray) -> list[str]:
    """The contact points on the ground at q: near y = 0 and near the lowest of them."""
    if not figure.contacts:
        return []
    h = contact_heights(figure, q)
    return [c for c, y in zip(figure.contacts, h, strict=True) if y < IN_CONTACT_M and y < h.min() + NEAR_LOWEST_M]

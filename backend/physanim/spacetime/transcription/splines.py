"""Clamped cubic B-splines over a phase's normalized time s in [0, 1] (Cohen 1992; Liu, Gortler &
Cohen 1994): knot vectors, the basis and its derivatives at given points, knot insertion, fits.

A phase's coordinate is q(s) = sum_j B_j(s) c_j with K control points c_j on the knot vector
[0, 0, 0, 0, interior..., 1, 1, 1, 1]: C2 inside the phase, q(0) = c_0 and q(1) = c_{K-1}. On span
m (between consecutive breakpoints) only c_m .. c_{m+3} are nonzero, so every point of the curve
depends on four control points: `local` gives their first index and weights.

Inserting a knot (refinement) gives a larger space that holds the old curve exactly; `refinement`
is the matrix that maps old control points to new ones (a least-squares fit on the finer space,
exact because the old curve lies in it).
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline

DEGREE = 3


@dataclass(frozen=True)
class Knots:
    """One phase's spline space: its interior knots in (0, 1), increasing."""

    interior: tuple[float, ...]

    @classmethod
    def uniform(cls, control_points: int) -> Knots:
        if control_points < DEGREE + 1:
            raise ValueError(f"a cubic B-spline needs at least {DEGREE + 1} control points, got {control_points}")
        spans = control_points - DEGREE
        return cls(tuple(float(i) / spans for i in range(1, spans)))

    @classmethod
    def on_nodes(cls, control_points: int, steps: int) -> Knots:
        """As uniform as the phase's steps + 1 collocation nodes allow, with every knot on a node (a span
        holds whole collocation intervals, at least one)."""
        if not DEGREE + 1 <= control_points <= steps + DEGREE:
            raise ValueError(f"a phase of {steps} intervals takes {DEGREE + 1} to {steps + DEGREE} control "
                             f"points, got {control_points}")
        spans = control_points - DEGREE
        return cls(tuple(round(i * steps / spans) / steps for i in range(1, spans)))

    @property
    def size(self) -> int:
        """The number of control points."""
        return len(self.interior) + DEGREE + 1

    @property
    def vector(self) -> np.ndarray:
        return np.concatenate([np.zeros(DEGREE + 1), self.interior, np.ones(DEGREE + 1)])

    @property
    def breakpoints(self) -> np.ndarray:
        """0, the interior knots, 1: the ends of the spans."""
        return np.concatenate([[0.0], self.interior, [1.0]])

    def span(self, s: float) -> int:
        """The span holding s (the last span holds s = 1)."""
        return int(min(np.searchsorted(self.breakpoints, s, side="right") - 1, len(self.interior)))

    def basis(self, s: np.ndarray, derivative: int = 0) -> np.ndarray:
        """(len(s), K): every basis function's `derivative`-th derivative (per unit of s) at s."""
        spline = BSpline(self.vector, np.eye(self.size), DEGREE, extrapolate=False)
        values = spline.derivative(derivative)(np.clip(np.asarray(s, float), 0.0, 1.0)) if derivative else \
            spline(np.clip(np.asarray(s, float), 0.0, 1.0))
        return np.nan_to_num(np.atleast_2d(values))

    def local(self, s: float) -> tuple[int, np.ndarray]:
        """The first of the four control points that act at s, and their weights (3 x 4): value, first
        and second derivative per unit of s."""
        m = self.span(s)
        return m, np.vstack([self.basis(np.array([s]), d)[0, m:m + DEGREE + 1] for d in range(3)])

    def support(self, j: int) -> tuple[float, float]:
        """The interval of s where control point j acts."""
        t = self.vector
        return float(t[j]), float(t[j + DEGREE + 1])

    def greville(self) -> np.ndarray:
        """Each control point's abscissa (the mean of its interior knots): where it sits on a plot."""
        t = self.vector
        return np.array([t[j + 1:j + DEGREE + 1].mean() for j in range(self.size)])

    def insert(self, knots: list[float]) -> Knots:
        return Knots(tuple(sorted(set(self.interior) | {float(k) for k in knots})))

    def refinement(self, finer: Knots) -> np.ndarray:
        """R (K_finer x K): the control points on `finer` of every curve of this space, c' = R c."""
        if not set(self.interior) <= set(finer.interior):
            raise ValueError("the finer space must keep every knot of this one")
        s = np.linspace(0.0, 1.0, 8 * finer.size + 1)
        return np.linalg.lstsq(finer.basis(s), self.basis(s), rcond=None)[0]

    def fit(self, s: np.ndarray, values: np.ndarray) -> np.ndarray:
        """Control points (K x columns) of the least-squares fit to values (len(s) x columns) at s."""
        return np.linalg.lstsq(self.basis(s), values, rcond=None)[0]


@dataclass(frozen=True)
class SplineLayout:
    """Every phase's spline space, in phase order."""

    phases: tuple[Knots, ...]

    @classmethod
    def uniform(cls, control_points: list[int]) -> SplineLayout:
        return cls(tuple(Knots.uniform(k) for k in control_points))

    @classmethod
    def on_nodes(cls, control_points: list[int], steps: list[int]) -> SplineLayout:
        return cls(tuple(Knots.on_nodes(k, n) for k, n in zip(control_points, steps, strict=True)))

    @property
    def sizes(self) -> list[int]:
        return [k.size for k in self.phases]

    @property
    def offsets(self) -> list[int]:
        """Each phase's first control point among all of them."""
        return np.concatenate([[0], np.cumsum(self.sizes)[:-1]]).astype(int).tolist()

    def key(self) -> str:
        return json.dumps([[round(k, 12) for k in p.interior] for p in self.phases])


def default_control_points(steps: int) -> int:
    """A span per collocation interval: the knots fall on the nodes, so a cubic over the phase (the
    particle's exact answer) is in the space, and a contact phase as short as one interval can still
    bend. Fewer spans are a coarser space (refinement starts there)."""
    return max(DEGREE + 1, steps + DEGREE)

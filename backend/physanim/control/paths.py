"""Keyframed paths: the invisible targets that objects follow, and references sampled from a motion.

A path is a list of keyframes (time, value); between them it is interpolated linearly or by a
cubic spline (C2, at rest at the first and last keyframe); before the first keyframe and after
the last it holds still. Sampling gives value, rate and acceleration, which is what a servo
(value, rate) and computed torque (all three) need.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator
from scipy.interpolate import CubicSpline

Interpolation = Literal["linear", "cubic"]
_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


class Keyframe(BaseModel):
    model_config = _STRICT

    time: float = Field(ge=0.0, le=1e4, description="s")
    value: list[float] = Field(min_length=1, max_length=64,
                               description="where the target is at that time (m for points, rad or m for joints)")


class KeyframedPath(BaseModel):
    """A target moving through keyframes."""

    model_config = _STRICT

    keyframes: list[Keyframe] = Field(min_length=1, max_length=1000, description="in increasing time")
    interpolation: Interpolation = Field(default="cubic", description="'linear' or 'cubic' (C2 spline, at rest at "
                                                                      "both ends)")

    @model_validator(mode="after")
    def _ordered(self) -> KeyframedPath:
        times = [k.time for k in self.keyframes]
        if any(b <= a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("keyframe times must increase strictly")
        sizes = {len(k.value) for k in self.keyframes}
        if len(sizes) > 1:
            raise ValueError(f"every keyframe needs a value of the same size; got sizes {sorted(sizes)}")
        return self

    @property
    def size(self) -> int:
        return len(self.keyframes[0].value)

    def sample(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(value, rate, acceleration), each (len(times), size)."""
        t = np.array([k.time for k in self.keyframes])
        y = np.array([k.value for k in self.keyframes], dtype=float)
        return sample_curve(t, y, np.asarray(times, dtype=float), self.interpolation)


def sample_curve(t: np.ndarray, y: np.ndarray, times: np.ndarray, interpolation: Interpolation
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Interpolate samples y (K, n) at t (K,) onto `times`, holding still outside [t_0, t_K-1]."""
    n = y.shape[1]
    if len(t) == 1:
        return np.broadcast_to(y[0], (len(times), n)).copy(), np.zeros((len(times), n)), np.zeros((len(times), n))
    clipped = np.clip(times, t[0], t[-1])
    inside = ((times >= t[0]) & (times <= t[-1]))[:, None]
    if interpolation == "linear":
        value = np.stack([np.interp(clipped, t, y[:, j]) for j in range(n)], axis=1)
        k = np.clip(np.searchsorted(t, clipped, side="right") - 1, 0, len(t) - 2)
        rate = (y[k + 1] - y[k]) / (t[k + 1] - t[k])[:, None]
        return value, rate * inside, np.zeros_like(value)
    spline = CubicSpline(t, y, axis=0, bc_type="clamped")
    return spline(clipped), spline(clipped, 1) * inside, spline(clipped, 2) * inside

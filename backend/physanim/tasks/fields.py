"""Spec vocabulary the task kinds share: signals given as samples over time.

(A model by name or inline, and states by coordinate name, are the models package's: models/fields.py.)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from physanim.limits import result_size_problem
from physanim.models.checks import FieldErrors
from physanim.models.schema import Model
from physanim.motion.capture import MotionCapture
from physanim.settings import get_settings
from physanim.tasks.base import SpecBase


class Samples(SpecBase):
    """A signal given as samples: `times` and one value per time for each name, interpolated piecewise
    linearly in between and held at the first and last values outside."""

    times: list[float] = Field(min_length=1, description="sample times (s), strictly increasing")
    values: dict[str, list[float]] = Field(default_factory=dict, description="name -> one value per sample time")

    @field_validator("times")
    @classmethod
    def _increasing(cls, times: list[float]) -> list[float]:
        limit = get_settings().max_steps
        if len(times) > limit:
            raise ValueError(f"at most {limit} samples are allowed on this server, got {len(times)}")
        if any(b <= a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("sample times must be strictly increasing (s)")
        return times

    @field_validator("values")
    @classmethod
    def _one_per_time(cls, values: dict[str, list[float]], info: Any) -> dict[str, list[float]]:
        times = info.data.get("times")
        if times is not None:
            for name, series in values.items():
                if len(series) != len(times):
                    raise ValueError(f"{name!r} has {len(series)} values for {len(times)} sample times")
        return values

    def at(self, names: Sequence[str], t: np.ndarray) -> np.ndarray:
        """(len(t), len(names)): each named signal at the times t; a name without samples is zero."""
        out = np.zeros((len(t), len(names)))
        for k, name in enumerate(names):
            if name in self.values:
                out[:, k] = np.interp(t, self.times, self.values[name])
        return out


def samples_or_bvh(value: Any, info: ValidationInfo) -> Any:
    """A before-validator for a trajectory field (after the spec's `model`): a `{"bvh": ...}` clip becomes the
    Samples of the model's coordinates it gives; anything else is left to Samples' own checks."""
    if isinstance(value, dict) and "bvh" in value and (model := info.data.get("model")) is not None:
        times, values = MotionCapture.model_validate(value).coordinates(model)
        return Samples(times=times.tolist(), values={name: v.tolist() for name, v in values.items()})
    return value


def articulated_sample_numbers(model: Model) -> int:
    """The numbers one sample of an articulated Motion carries: coordinates, a pose (7) per body, actuator
    forces and three contact-force components per point (an estimate, within the few series tasks add)."""
    return model.nq + 7 * len(model.bodies) + model.nu + 3 * sum(len(b.contacts) for b in model.bodies)


def check_result_size(title: str, steps: int, every: int | None, model: Model) -> None:
    """A spec's `output_every` keeps a result the server can send (a 422 at output_every, before anything runs:
    20 s of the humanoid at 0.1 ms with every step kept was a 445 MB result)."""
    said = result_size_problem(steps, every, articulated_sample_numbers(model))
    if said is not None:
        errors = FieldErrors()
        errors.add(("output_every",), every, "result_too_large", said)
        errors.raise_if_any(title)

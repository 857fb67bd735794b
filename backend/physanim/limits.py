"""The server's limits on a task's size (steps, simulated time), enforced when a spec is validated, so a
request never starts a job it cannot finish. The numbers live in settings."""

import math
from typing import Annotated

from pydantic import AfterValidator, ValidationInfo

from physanim.settings import get_settings


def _check_steps(value: int) -> int:
    limit = get_settings().max_steps
    if value > limit:
        raise ValueError(f"at most {limit} steps are allowed on this server, got {value}")
    return value


def _check_duration(value: float) -> float:
    limit = get_settings().max_duration_s
    if value > limit:
        raise ValueError(f"at most {limit} s of motion are allowed on this server, got {value}")
    return value


StepsLimit = Annotated[int, AfterValidator(_check_steps)]
DurationLimit = Annotated[float, AfterValidator(_check_duration)]


def step_count(duration: float, dt: float) -> int:
    """Steps of dt in duration, within the server's limit (a ValueError names both)."""
    limit = get_settings().max_steps
    ratio = duration / dt  # inf for a dt of 5e-324 s, which int() cannot take
    n = max(1, int(round(ratio))) if math.isfinite(ratio) else limit + 1
    if n > limit:
        steps = n if math.isfinite(ratio) else "infinitely many"
        raise ValueError(f"{duration:g} s in steps of {dt:g} s is {steps} steps; at most {limit} are allowed on this "
                         "server (use a longer step or a shorter duration)")
    return n


def dt_within_step_limit(dt: float, info: ValidationInfo) -> float:
    """A field validator for a `dt` (after its `duration`): duration / dt steps within the limit.

    Use: `_steps_within_limit = field_validator("dt")(dt_within_step_limit)`."""
    if (duration := info.data.get("duration")) is not None:
        step_count(duration, dt)
    return dt


def result_size_problem(steps: int, every: int | None, per_sample: int) -> str | None:
    """What is wrong with a result kept every `every` steps of `steps` (None: the builder's default, bounded),
    if it is over the server's limit: how many numbers it would be and what output_every would fit."""
    if every is None:
        return None
    samples = steps // every + 2
    limit = get_settings().max_result_numbers
    if samples * per_sample <= limit:
        return None
    fits = -(-steps * per_sample // limit)
    return (f"keeps {samples} samples of {per_sample} numbers, {samples * per_sample:,} in all; this server sends "
            f"at most {limit:,} (PHYSANIM_MAX_RESULT_NUMBERS): use output_every {fits} or more")

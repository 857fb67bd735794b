"""What every task spec shares: strictness, and the limits that settings impose."""

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationInfo

from physanim.settings import get_settings


class SpecBase(BaseModel):
    """Every task spec: strict about unknown fields and about NaN or infinite numbers."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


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


# Limits live in settings, so these are checked at validation time, not by the solver.
StepsLimit = Annotated[int, AfterValidator(_check_steps)]
DurationLimit = Annotated[float, AfterValidator(_check_duration)]


def step_count(duration: float, dt: float) -> int:
    """Steps of dt in duration, within the server's limit (a ValueError names both)."""
    n = max(1, int(round(duration / dt)))
    limit = get_settings().max_steps
    if n > limit:
        raise ValueError(f"{duration:g} s in steps of {dt:g} s is {n} steps; at most {limit} are allowed on this "
                         "server (use a longer step or a shorter duration)")
    return n


def dt_within_step_limit(dt: float, info: ValidationInfo) -> float:
    """A field validator for a spec's `dt` (after its `duration`): duration / dt steps within the limit.

    Use: `_steps_within_limit = field_validator("dt")(dt_within_step_limit)`."""
    if (duration := info.data.get("duration")) is not None:
        step_count(duration, dt)
    return dt


class SpecReferenceError(ValueError):
    """A spec names something by id (another job) that cannot be used; `loc` is the field that names it."""

    def __init__(self, loc: tuple[str | int, ...], message: str):
        super().__init__(message)
        self.loc = loc

"""What every task spec shares: strictness, and the limits that settings impose."""

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict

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

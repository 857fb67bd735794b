"""Progress and stop: the only two things a long computation sees of whoever runs it.

Solvers and simulations take `report` and `should_stop` callables; they never import an engine.
"""

from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class Progress:
    """One solver iteration (or simulation chunk), as the job shows it."""

    iteration: int
    objective: float | None = None
    constraint_violation: float | None = None
    message: str = ""

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


ReportFn = Callable[[Progress], None]
StopFn = Callable[[], bool]


def no_report(progress: Progress) -> None:
    """The report of a computation nobody watches."""


def never_stop() -> bool:
    return False

"""Progress and stop: the only two things a long computation sees of whoever runs it.

Solvers and simulations take `report` and `should_stop` callables; they never import an engine.

A spacetime solve's progress may carry its current iterate (`Progress.iterate`: the motion the solver holds
now, sample times and coordinates, no forces), so a job can show the motion taking shape. An `IterateGate`
says which iterations carry one: every PHYSANIM_ITERATE_EVERY iterations (default 2; 0: none) and no more
often than once per PHYSANIM_ITERATE_INTERVAL_S (default 0.2 s), so the solver is not held back.
"""

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

ITERATE_EVERY = 2
ITERATE_INTERVAL_S = 0.2


@dataclass(frozen=True)
class Progress:
    """One solver iteration (or simulation chunk), as the job shows it."""

    iteration: int
    objective: float | None = None
    constraint_violation: float | None = None
    message: str = ""
    # the solver's current iterate, when this iteration carries one: {"iteration", "times", "coordinates"}
    iterate: dict[str, Any] | None = field(default=None, compare=False, repr=False)

    def as_dict(self) -> dict[str, Any]:
        """The progress a job stores and shows (the iterate travels apart: see jobs/reporting.py)."""
        return {"iteration": self.iteration, "objective": self.objective,
                "constraint_violation": self.constraint_violation, "message": self.message}


ReportFn = Callable[[Progress], None]
StopFn = Callable[[], bool]


def no_report(progress: Progress) -> None:
    """The report of a computation nobody watches."""


def never_stop() -> bool:
    return False


class IterateGate:
    """Which iterations of one solve carry the current iterate: every `every`-th, at most one per `interval_s`.

    Defaults from the environment (PHYSANIM_ITERATE_EVERY, PHYSANIM_ITERATE_INTERVAL_S), read when a gate is
    made, so a job process follows its server's settings."""

    def __init__(self, every: int | None = None, interval_s: float | None = None):
        self.every = every if every is not None else int(os.environ.get("PHYSANIM_ITERATE_EVERY", ITERATE_EVERY))
        self.interval_s = interval_s if interval_s is not None else float(
            os.environ.get("PHYSANIM_ITERATE_INTERVAL_S", ITERATE_INTERVAL_S))
        self._last: float | None = None

    @property
    def enabled(self) -> bool:
        return self.every > 0

    def due(self, iteration: int) -> bool:
        if self.every <= 0 or iteration % self.every:
            return False
        now = time.monotonic()
        if self._last is not None and now - self._last < self.interval_s:
            return False
        self._last = now
        return True

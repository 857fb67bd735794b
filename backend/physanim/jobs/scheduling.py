"""Which queued jobs start next: two priority classes and fairness between owners.

A job is `interactive` (a short job a person waits for: it runs at most `interactive_timeout_s`) or
`batch`. An engine has `general` slots, which take either class, and `reserved` slots, which only
interactive jobs take, so a short job a person waits for starts while long ones fill the general
slots. Interactive jobs go before batch jobs. Within a class the owners take turns: the next job is
the oldest of the owner with the fewest jobs running, and among those the owner whose last job
started longest ago (or never), so one owner's fifty queued jobs do not hold another owner's one
behind them, even on one slot.

Pure: the embedded engine calls it with the store's queue and its own running jobs.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, MutableMapping, Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Literal

Priority = Literal["interactive", "batch"]
PRIORITIES: tuple[Priority, ...] = ("interactive", "batch")


@dataclass(frozen=True)
class Queued:
    id: str
    owner: str | None
    priority: Priority
    created_at: datetime


@dataclass(frozen=True)
class Running:
    owner: str | None
    priority: Priority
    reserved: bool  # it holds a reserved slot


@dataclass(frozen=True)
class Start:
    id: str
    reserved: bool  # it takes a reserved slot (else a general one)


def next_starts(queued: Sequence[Queued], running: Sequence[Running], *, general: int, reserved: int,
                last_start: Mapping[str | None, int] | None = None) -> list[Start]:
    """The queued jobs to start now, in order, and the kind of slot each takes. last_start: owner -> the number
    of its last start, counting up (the engine keeps it; `note_start` updates it)."""
    free_general = general - sum(1 for r in running if not r.reserved)
    free_reserved = reserved - sum(1 for r in running if r.reserved)
    per_owner = Counter(r.owner for r in running)
    last = dict(last_start or {})
    turn = max(last.values(), default=0)
    waiting = {p: [q for q in queued if q.priority == p] for p in PRIORITIES}
    starts: list[Start] = []
    for priority in PRIORITIES:
        jobs = waiting[priority]
        while jobs:
            # an interactive job takes a reserved slot first, keeping the general ones for batch work
            if priority == "interactive" and free_reserved > 0:
                take_reserved = True
            elif free_general > 0:
                take_reserved = False
            else:
                break
            # the owner with the fewest running, then the one whose turn came longest ago; its oldest job
            pick = min(jobs, key=lambda q: (per_owner[q.owner], last.get(q.owner, -1), q.created_at, q.id))
            jobs.remove(pick)
            per_owner[pick.owner] += 1
            turn += 1
            last[pick.owner] = turn
            if take_reserved:
                free_reserved -= 1
            else:
                free_general -= 1
            starts.append(Start(pick.id, take_reserved))
    return starts


def note_start(last_start: MutableMapping[str | None, int], owner: str | None) -> None:
    """Count a start of `owner`'s job as next_starts counts turns (the engine calls it per job it started)."""
    last_start[owner] = max(last_start.values(), default=0) + 1


def timeout_words(priority: Priority, limit: float) -> str:
    """Why a job past its time limit was stopped; an interactive job's limit is the short one."""
    if priority == "interactive":
        return (f"the job ran past the {limit:g} s an interactive job may run and was stopped; submit it with "
                "priority=batch")
    return f"the job ran past its time limit of {limit:g} s and was stopped"

"""Which queued job starts next (jobs/scheduling.py): interactive before batch, a reserved slot that only
interactive jobs take, and owners taking turns, also on one slot."""

from datetime import UTC, datetime, timedelta

from physanim.jobs.scheduling import Queued, Running, next_starts, note_start

T0 = datetime(2026, 12, 25, tzinfo=UTC)


def queued(name: str, owner: str | None, priority: str = "batch", at: int = 0) -> Queued:
    return Queued(name, owner, priority, T0 + timedelta(seconds=at))  # type: ignore[arg-type]


def ids(starts) -> list[str]:  # noqa: ANN001
    return [s.id for s in starts]


def test_interactive_jobs_go_first_and_take_the_reserved_slot_before_a_general_one() -> None:
    queue = [queued("b1", None, at=0), queued("i1", None, "interactive", at=1), queued("b2", None, at=2)]
    starts = next_starts(queue, [], general=1, reserved=1)
    assert [(s.id, s.reserved) for s in starts] == [("i1", True), ("b1", False)]
    # a second interactive job takes the general slot when the reserved one is taken
    queue.append(queued("i2", None, "interactive", at=3))
    starts = next_starts(queue, [], general=1, reserved=1)
    assert [(s.id, s.reserved) for s in starts] == [("i1", True), ("i2", False)]


def test_a_batch_job_never_takes_a_reserved_slot() -> None:
    busy = [Running(None, "batch", reserved=False)]
    assert next_starts([queued("b1", None)], busy, general=1, reserved=1) == []
    # while the general slot is busy with long work, a short job still starts
    starts = next_starts([queued("b1", None), queued("i1", None, "interactive", at=5)], busy, general=1, reserved=1)
    assert [(s.id, s.reserved) for s in starts] == [("i1", True)]
    assert next_starts([queued("i2", None, "interactive")], [*busy, Running(None, "interactive", True)],
                       general=1, reserved=1) == []


def test_owners_take_turns_on_one_slot() -> None:
    """Alice queued three jobs before Bob's one: Bob's goes second, not fourth; then Alice's in order."""
    queue = [queued("a1", "alice", at=0), queued("a2", "alice", at=1), queued("a3", "alice", at=2),
             queued("b1", "bob", at=3)]
    last: dict[str | None, int] = {}
    order = []
    while queue:  # one slot: start one, run it to its end, pick again
        (start,) = next_starts(queue, [], general=1, reserved=0, last_start=last)
        order.append(start.id)
        note_start(last, next(q.owner for q in queue if q.id == start.id))
        queue = [q for q in queue if q.id != start.id]
    assert order == ["a1", "b1", "a2", "a3"]


def test_the_owner_with_fewer_running_jobs_goes_first_on_several_slots() -> None:
    running = [Running("alice", "batch", False)]
    queue = [queued("a2", "alice", at=0), queued("a3", "alice", at=1), queued("b1", "bob", at=2),
             queued("c1", "carol", at=3)]
    assert ids(next_starts(queue, running, general=3, reserved=0)) == ["b1", "c1"]
    assert ids(next_starts(queue, running, general=4, reserved=0)) == ["b1", "c1", "a2"]

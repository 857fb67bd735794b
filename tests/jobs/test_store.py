"""The store's reads by status, which the rq monitor and /api/health rely on."""

from datetime import timedelta

import pytest

from physanim.jobs.store import JobStore, utcnow


def test_jobs_by_status_counted_listed_and_filtered_by_age(store: JobStore) -> None:
    jobs = [store.create("particle", {"kind": "particle", "end": 1.0 + k}) for k in range(3)]
    assert store.claim(jobs[1].id, "test")
    assert store.count_with_status("queued") == 2 and store.count_with_status("running") == 1
    assert store.count_with_status("failed") == 0
    queued = store.with_status("queued")
    assert [j.id for j in queued] == [jobs[0].id, jobs[2].id]  # oldest first
    assert all(j.spec["kind"] == "particle" and j.status == "queued" for j in queued)
    assert store.with_status("queued", created_before=jobs[0].created_at) == []
    later = utcnow() + timedelta(seconds=1)
    assert [j.id for j in store.with_status("queued", created_before=later)] == [jobs[0].id, jobs[2].id]
    assert [j.id for j in store.with_status("queued", limit=1)] == [jobs[0].id]


def test_the_queue_as_the_scheduler_reads_it_owners_and_priorities_oldest_first(store: JobStore) -> None:
    a = store.create("particle", {"kind": "particle"}, owner="alice")
    b = store.create("particle", {"kind": "particle"}, owner="bob", priority="interactive")
    c = store.create("particle", {"kind": "particle"})
    assert store.claim(a.id, "test")
    assert [(q.id, q.owner, q.priority) for q in store.queue()] == [(b.id, "bob", "interactive"), (c.id, None, "batch")]
    assert (store.get(b.id).priority, store.get(a.id).priority) == ("interactive", "batch")


@pytest.mark.parametrize("engine", ["sqlite", "postgresql"])
def test_an_id_that_cannot_be_a_job_never_reaches_the_database(engine: str, store: JobStore,
                                                               request: pytest.FixtureRequest) -> None:
    """PostgreSQL refuses a NUL byte in text: a job id holding one answered 500 on GET, result and cancel."""
    if engine == "postgresql":
        store = JobStore(request.getfixturevalue("postgres_url"))
        store.migrate()
    try:
        job = store.create("particle", {"kind": "particle"})
        for bad in ("ab\x00cd", job.id[:-1] + "\x00", "x" * 10_000, job.id.upper()):
            assert store.get(bad) is None and store.result_json(bad) is None and store.warm_start_json(bad) is None
        assert store.get(job.id) is not None
    finally:
        if engine == "postgresql":
            store.close()

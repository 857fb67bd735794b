"""The store's reads by status, which the rq monitor and /api/health rely on."""

from datetime import timedelta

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

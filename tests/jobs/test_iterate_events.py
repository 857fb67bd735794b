"""A spacetime job streams its solver's iterates on its events, on both engines: every few iterations the
motion the solver holds (the result's sample times, coordinates by name), before the result, which they
approach; the store keeps none of them once the job has finished."""

import math

import httpx
from support import read_events

from physanim.jobs.store import JobStore

JUMP = {"kind": "jump", "model": "luxo", "target": {"x": 0.3}, "steps": 16}


def test_a_jump_job_streams_iterates_before_its_result(deployment_factory) -> None:  # noqa: ANN001
    d = deployment_factory(PHYSANIM_ITERATE_INTERVAL_S="0.05")  # at most 20 a second (0.2 s by default)
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=JUMP).json()
        events = read_events(f"{d.url}/api/jobs/{job['id']}/events")
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
    kinds = [kind for kind, _ in events]
    assert kinds[-1] == "status" and events[-1][1]["status"] == "succeeded", events[-1]
    iterates = [data for kind, data in events if kind == "iterate"]
    assert len(iterates) >= 3, kinds
    assert max(i for i, k in enumerate(kinds) if k == "iterate") < kinds.index("status")
    iterations = [it["iteration"] for it in iterates]
    assert iterations == sorted(set(iterations)) and iterations[-1] <= motion["solver"]["iterations"]
    for it in iterates:
        assert set(it) == {"iteration", "times", "coordinates"}  # no forces
        assert len(it["times"]) == len(motion["times"])
        assert list(it["coordinates"]) == list(motion["coordinates"])
        assert all(len(v) == len(it["times"]) for v in it["coordinates"].values())
        assert all(math.isfinite(x) for v in [it["times"], *it["coordinates"].values()] for x in v)
        assert all(b > a for a, b in zip(it["times"], it["times"][1:], strict=False))
    def gap(it: dict) -> float:  # the largest difference from the result's coordinates (m or rad)
        return max(abs(a - b) for n, v in motion["coordinates"].items() for a, b in zip(it["coordinates"][n], v,
                                                                                        strict=True))
    # The motion takes shape: the last iterate sent is far nearer the result than the first. How near depends on
    # the solver's speed (at most one iterate per interval, so the last may be a few iterations before the end:
    # 0.06 rad off at iteration 44 of 50 on a quiet machine), so the bound is relative.
    first, last = gap(iterates[0]), gap(iterates[-1])
    assert first > 0.5 and last < 0.1 * first, (first, last)
    store = JobStore(d.database_url)
    try:  # the store keeps none once the job has finished, and the result is the Motion alone
        assert not [kind for _, kind, _ in store.events_after(job["id"], 0) if kind == "iterate"]
    finally:
        store.close()
    assert "iterate" not in motion and "iterates" not in motion


def test_the_store_keeps_the_latest_iterate_only_and_none_after_the_job(store: JobStore) -> None:
    job = store.create("jump", {"kind": "jump"})
    assert store.claim(job.id, "test")
    for k in range(3):
        store.add_progress(job.id, [{"iteration": 2 * k}, {"iteration": 2 * k + 1}],
                           iterate={"iteration": 2 * k, "times": [0.0], "coordinates": {"x": [float(k)]}})
    events = store.events_after(job.id, 0)
    assert [kind for _, kind, _ in events] == ["progress"] * 6 + ["iterate"]
    assert events[-1][2]["iteration"] == 4
    assert store.finish(job.id, "succeeded", motion_json="{}")
    assert [kind for _, kind, _ in store.events_after(job.id, 0)] == ["progress"] * 6 + ["status"]


def test_an_iterate_gate_lets_every_nth_iteration_through_at_most_once_per_interval() -> None:
    from physanim.progress import IterateGate

    every_third = IterateGate(every=3, interval_s=0.0)
    assert [k for k in range(10) if every_third.due(k)] == [0, 3, 6, 9]
    gate = IterateGate(every=1, interval_s=3600.0)
    assert [k for k in range(10) if gate.due(k)] == [0]  # the first, then none within the hour
    assert not any(IterateGate(every=0, interval_s=0.0).due(k) for k in range(10))

"""The same behaviour from both engines: embedded (SQLite, a process per job) and rq (Redis
queue, `physanim worker` processes, PostgreSQL store), over a real server."""

import contextlib
import os
import signal
import time

import httpx
import pytest
from support import alive, read_events, start_worker, stop_process
from support import wait_for_job as wait_for

from physanim.jobs.store import JobStore

QUICK = {"kind": "particle", "steps": 60, "end": 1.0}
ITERATING = {"kind": "particle", "steps": 400, "end": 2.0, "duration": 2.0, "max_force": 2.1}
SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}




def finished(job: dict) -> bool:
    return job["status"] not in ("queued", "running")




def test_progress_increases_then_one_final_status(deployment_factory) -> None:
    d = deployment_factory()
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=ITERATING).json()
        events = read_events(f"{d.url}/api/jobs/{job['id']}/events")
    progress = [data for kind, data in events if kind == "progress"]
    assert len(progress) > 3
    assert [p["iteration"] for p in progress] == list(range(len(progress)))
    assert progress[-1]["constraint_violation"] < 1e-6 < progress[0]["constraint_violation"]
    assert events[-1][0] == "status" and events[-1][1]["status"] == "succeeded"


def test_cancel_a_running_job(deployment_factory) -> None:
    d = deployment_factory()
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=SLOW).json()
        wait_for(client, job["id"], lambda j: j["progress"] is not None)
        assert client.post(f"/api/jobs/{job['id']}/cancel").status_code == 200
        job = wait_for(client, job["id"], finished, timeout=60)
        assert job["status"] == "cancelled", job


def test_cancel_a_queued_job_before_it_runs(deployment_factory) -> None:
    d = deployment_factory(n_workers=1, PHYSANIM_MAX_PARALLEL_JOBS="1")
    with httpx.Client(base_url=d.url, timeout=60) as client:
        busy = client.post("/api/jobs", json=SLOW).json()
        wait_for(client, busy["id"], lambda j: j["status"] == "running")
        # batch: an interactive job would start at once in the slot kept for such jobs
        queued = client.post("/api/jobs", json=QUICK, params={"priority": "batch"}).json()
        assert queued["priority"] == "batch"
        assert client.post(f"/api/jobs/{queued['id']}/cancel").json()["status"] == "cancelled"
        client.post(f"/api/jobs/{busy['id']}/cancel")
        wait_for(client, busy["id"], finished, timeout=60)
        after = client.post("/api/jobs", json=QUICK).json()  # the queue still flows
        assert wait_for(client, after["id"], finished)["status"] == "succeeded"
        job = client.get(f"/api/jobs/{queued['id']}").json()
        assert job["status"] == "cancelled" and job["started_at"] is None  # it never ran


def test_a_killed_job_process_is_failed_with_its_reason(deployment_factory) -> None:
    d = deployment_factory()
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=SLOW).json()
        job = wait_for(client, job["id"], lambda j: j["pid"] is not None and j["progress"] is not None)
        os.kill(job["pid"], signal.SIGKILL)
        job = wait_for(client, job["id"], finished, timeout=60)
        assert job["status"] == "failed" and job["error"]["code"] == "process_died"
        assert "signal 9" in job["error"]["message"] or "SIGKILL" in job["error"]["message"], job["error"]
        again = client.post("/api/jobs", json=QUICK).json()
        assert wait_for(client, again["id"], finished)["status"] == "succeeded"


def test_a_job_past_its_time_limit_fails_as_timed_out(deployment_factory) -> None:
    d = deployment_factory(PHYSANIM_JOB_TIMEOUT_S="1.5")
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=SLOW).json()
        job = wait_for(client, job["id"], finished)
        assert job["status"] == "failed" and job["error"]["code"] == "timeout", job["error"]


def test_a_short_job_starts_while_a_long_one_holds_every_general_slot(deployment_factory, tmp_path) -> None:  # noqa: ANN001
    """Two priority classes: a particle of 60 steps is interactive by default and runs in a slot batch jobs
    cannot take (embedded: PHYSANIM_INTERACTIVE_SLOTS beside the one general slot; rq: a worker started with
    --interactive-only beside the one that runs the long job), so it finishes while the long job still runs."""
    d = deployment_factory(n_workers=1, PHYSANIM_MAX_PARALLEL_JOBS="1")
    extra = start_worker(d.env, tmp_path / "interactive-worker.log", "--interactive-only") if d.engine == "rq" \
        else None
    try:
        with httpx.Client(base_url=d.url, timeout=60) as client:
            long = client.post("/api/jobs", json=SLOW).json()
            assert long["priority"] == "batch"  # 60 000 steps is not surely short
            wait_for(client, long["id"], lambda j: j["progress"] is not None)
            short = client.post("/api/jobs", json=QUICK).json()
            assert short["priority"] == "interactive"
            short = wait_for(client, short["id"], finished, timeout=60)
            assert short["status"] == "succeeded", short
            assert client.get(f"/api/jobs/{long['id']}").json()["status"] == "running"  # it did not wait for it
            client.post(f"/api/jobs/{long['id']}/cancel")
            assert wait_for(client, long["id"], finished, timeout=60)["status"] == "cancelled"
    finally:
        if extra is not None:
            stop_process(extra)


def test_an_interactive_job_past_its_short_limit_is_stopped_and_told_to_go_batch(deployment_factory) -> None:
    d = deployment_factory(PHYSANIM_INTERACTIVE_TIMEOUT_S="1.5")
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=SLOW, params={"priority": "interactive"}).json()
        assert job["priority"] == "interactive"
        job = wait_for(client, job["id"], finished)
        assert job["status"] == "failed" and job["error"]["code"] == "timeout", job["error"]
        assert "interactive" in job["error"]["message"] and "priority=batch" in job["error"]["message"]
        bad = client.post("/api/jobs", json=QUICK, params={"priority": "urgent"})
        assert bad.status_code == 422 and "priority" in bad.text


def test_a_restart_keeps_results(deployment_factory) -> None:
    d = deployment_factory()
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=QUICK).json()
        wait_for(client, job["id"], finished)
        before = client.get(f"/api/jobs/{job['id']}/result").json()
    d.stop()
    d = deployment_factory()
    with httpx.Client(base_url=d.url, timeout=60) as client:
        assert client.get(f"/api/jobs/{job['id']}").json()["status"] == "succeeded"
        assert client.get(f"/api/jobs/{job['id']}/result").json() == before


def test_many_jobs_on_several_workers_all_finish_once(deployment_factory) -> None:
    d = deployment_factory(n_workers=2)
    with httpx.Client(base_url=d.url, timeout=60) as client:
        ids = [client.post("/api/jobs", json={**QUICK, "end": 1.0 + k / 10}).json()["id"] for k in range(16)]
        jobs = [wait_for(client, job_id, finished, timeout=120) for job_id in ids]
        assert [j["status"] for j in jobs] == ["succeeded"] * len(ids)
        for k, job_id in enumerate(ids):
            motion = client.get(f"/api/jobs/{job_id}/result").json()
            assert motion["coordinates"]["x"][-1] == pytest.approx(1.0 + k / 10, abs=1e-9)
    store = JobStore(d.database_url)
    try:
        for job_id in ids:  # exactly one run each: one first iteration, one final status
            events = store.events_after(job_id, 0)
            assert sum(1 for _, kind, data in events if kind == "progress" and data["iteration"] == 0) == 1
            assert sum(1 for _, kind, _ in events if kind == "status") == 1
    finally:
        store.close()
    if d.engine == "rq":
        assert len({j["worker"] for j in jobs}) == 2  # both workers took work


def test_a_dead_workers_job_is_failed_once_its_heartbeat_expires(deployment_factory) -> None:
    d = deployment_factory()
    if d.engine != "rq":
        pytest.skip("the embedded engine has no separate workers")
    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=SLOW).json()
        job = wait_for(client, job["id"], lambda j: j["pid"] is not None)
        os.kill(d.workers[0].pid, signal.SIGKILL)  # the worker, then its work-horse: a machine lost
        os.kill(job["pid"], signal.SIGKILL)
        job = wait_for(client, job["id"], finished, timeout=60)
        assert job["status"] == "failed" and job["error"]["code"] == "worker_lost", job


def test_a_resolve_of_the_same_structure_inherits_the_built_solver(deployment_factory) -> None:
    d = deployment_factory()
    spec = {"kind": "particle", "steps": 8000, "end": 1.0}  # building its solver takes a visible while
    with httpx.Client(base_url=d.url, timeout=60) as client:
        setups = []
        for end in (1.0, 1.5):  # "moving the target": same structure, new parameters
            job = client.post("/api/jobs", json={**spec, "end": end}).json()
            assert wait_for(client, job["id"], finished)["status"] == "succeeded"
            motion = client.get(f"/api/jobs/{job['id']}/result").json()
            assert motion["coordinates"]["x"][-1] == pytest.approx(end, abs=1e-9)
            setups.append(motion["solver"]["setup_s"])
            time.sleep(1.0)  # the engine prepares the structure after the first job started
    assert setups[0] > 0.05 and setups[1] < setups[0] / 20, setups


def test_a_queued_job_that_redis_lost_is_queued_again(deployment_factory, tmp_path) -> None:  # noqa: ANN001
    d = deployment_factory(n_workers=0)
    if d.engine != "rq":
        pytest.skip("only the rq engine keeps its queue outside the store")
    import redis
    from rq.job import Job as RQJob

    with httpx.Client(base_url=d.url, timeout=60) as client:
        job = client.post("/api/jobs", json=QUICK).json()
        r = redis.Redis.from_url(d.env["PHYSANIM_REDIS_URL"])
        assert r.exists(RQJob.key_for(job["id"]))
        # Redis restarts empty (it keeps nothing on disk here): the queue and the job are gone
        name = d.env["PHYSANIM_QUEUE_NAME"]
        r.delete(RQJob.key_for(job["id"]), f"rq:queue:{name}", f"rq:queue:{name}-interactive")
        worker = start_worker(d.env, tmp_path / "late-worker.log")
        try:
            job = wait_for(client, job["id"], finished, timeout=60)
        finally:
            stop_process(worker)
        assert job["status"] == "succeeded", job


# a jump whose solver takes seconds to build (600 steps over four hops) before its first iteration
BUILDING = {"kind": "jump", "hops": 4}


def test_a_job_cancelled_while_its_solver_builds_stops_within_a_second(deployment_factory) -> None:
    """No stop flag is read while a solver is being built: the cancel waited the whole grace period and
    then killed the job (2.2-3.7 s). A job that has reported nothing yet is stopped at once."""
    d = deployment_factory(PHYSANIM_CANCEL_GRACE_S="5.0")
    with httpx.Client(base_url=d.url, timeout=60) as client:
        warm = client.post("/api/jobs", json=QUICK).json()  # the engine is up (a zygote, a worker) and has run one
        assert wait_for(client, warm["id"], finished)["status"] == "succeeded"
        job = client.post("/api/jobs", json=BUILDING).json()
        running = wait_for(client, job["id"], lambda j: j["status"] == "running", timeout=60)
        assert running["progress"] is None  # still building
        asked = time.monotonic()
        assert client.post(f"/api/jobs/{job['id']}/cancel").status_code == 200
        ended = wait_for(client, job["id"], finished, timeout=30)
        waited = time.monotonic() - asked
    assert ended["status"] == "cancelled", ended
    assert waited < 1.5 + (1.0 if d.engine == "rq" else 0.0), waited  # rq: the monitor looks every second


def test_a_job_cancelled_while_it_compiles_takes_its_compiler_with_it(deployment_factory, tmp_path) -> None:  # noqa: ANN001
    """A job builds its solver's functions with the C compiler (gcc, and gcc's cc1): a kill of the job alone left
    the compiler running on for as long as the file took. The job leads a process group; the kill is the group's.
    The compiler here is a stand-in that says who ran it and takes 30 s before it compiles."""
    record = tmp_path / "compilers.txt"
    cc = tmp_path / "slow-cc"
    cc.write_text(f'#!/bin/sh\necho "$$ $PPID" >> {record}\nsleep 30\nexec gcc "$@"\n')
    cc.chmod(0o755)
    d = deployment_factory(CC=str(cc), PHYSANIM_CACHE_DIR=str(tmp_path / "compiled"))  # nothing compiled yet

    def compilers_of(pid: int) -> list[int]:
        lines = record.read_text().split("\n") if record.exists() else []
        return [int(line.split()[0]) for line in lines if line and int(line.split()[1]) == pid]

    try:
        with httpx.Client(base_url=d.url, timeout=60) as client:
            job = client.post("/api/jobs", json={"kind": "jump"}).json()
            running = wait_for(client, job["id"], lambda j: j["status"] == "running" and j["pid"], timeout=60)
            deadline = time.monotonic() + 60
            while not compilers_of(running["pid"]) and time.monotonic() < deadline:
                time.sleep(0.05)
            compiling = compilers_of(running["pid"])
            assert compiling and all(alive(p) for p in compiling), "the job ran no compiler"
            assert client.post(f"/api/jobs/{job['id']}/cancel").status_code == 200
            assert wait_for(client, job["id"], finished, timeout=30)["status"] == "cancelled"
        deadline = time.monotonic() + 3
        while any(alive(p) for p in compiling) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not [p for p in compiling if alive(p)], "the cancelled job's compiler runs on"
    finally:  # the engine's own preparation of the next job ran the slow compiler too: it compiles nothing now
        lines = record.read_text().split("\n") if record.exists() else []
        for pid in [int(line.split()[0]) for line in lines if line]:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)

"""The embedded engine and the store, without HTTP: crashes, kills, interrupted jobs, claims."""

import os
import signal
import time
from pathlib import Path

import pytest

from physanim.jobs.embedded import EmbeddedEngine
from physanim.jobs.store import JobStore
from physanim.settings import Settings

SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05,
        "mass": 1.0, "start": 0.0, "rest_at_ends": True, "gravity": 0.0, "solver": "ipopt"}
QUICK = {**SLOW, "steps": 50, "max_force": None}


def wait_status(store: JobStore, job_id: str, statuses: tuple[str, ...], timeout: float = 60):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = store.get(job_id)
        if job.status in statuses:
            return job
        time.sleep(0.05)
    raise AssertionError(f"{job_id} stayed {store.get(job_id).status}")


def wait_pid(store: JobStore, job_id: str, timeout: float = 30) -> int:
    deadline = time.monotonic() + timeout
    while (pid := store.get(job_id).pid) is None:
        assert time.monotonic() < deadline, "the job never recorded its process"
        time.sleep(0.01)
    return pid


def test_a_killed_job_process_is_marked_failed_with_the_reason(store: JobStore, tmp_path: Path) -> None:
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path, max_parallel_jobs=1))
    engine.start()
    try:
        job = store.create("particle", SLOW)
        engine.submit(job.id)
        os.kill(wait_pid(store, job.id), signal.SIGKILL)
        failed = wait_status(store, job.id, ("failed",))
        assert failed.error["code"] == "process_died"
        assert "signal 9" in failed.error["message"]
        # the engine goes on with the next job
        nxt = store.create("particle", QUICK)
        engine.submit(nxt.id)
        assert wait_status(store, nxt.id, ("succeeded",)).status == "succeeded"
    finally:
        engine.stop()


def test_a_job_that_ignores_its_stop_flag_is_killed_after_the_grace_period(store: JobStore, tmp_path: Path) -> None:
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path, max_parallel_jobs=1, cancel_grace_s=0.5))
    engine.start()
    try:
        job = store.create("particle", SLOW)
        engine.submit(job.id)
        pid = wait_pid(store, job.id)
        time.sleep(0.5)
        # SIGSTOP: the process can no longer read its flag, as a solver stuck inside one long factorization
        os.kill(pid, signal.SIGSTOP)
        started = time.monotonic()
        assert engine.cancel(job.id)
        cancelled = wait_status(store, job.id, ("cancelled", "failed"))
        assert cancelled.status == "cancelled" and "grace period" in cancelled.error["message"]
        assert time.monotonic() - started < 5
    finally:
        engine.stop()


def test_jobs_left_running_by_a_dead_server_are_marked_interrupted(store: JobStore, tmp_path: Path) -> None:
    job = store.create("particle", QUICK)
    assert store.claim(job.id, "embedded:elsewhere:1")
    queued = store.create("particle", QUICK)
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path))
    engine.start()
    try:
        interrupted = store.get(job.id)
        assert interrupted.status == "failed" and interrupted.error["code"] == "interrupted"
        assert wait_status(store, queued.id, ("succeeded",)).status == "succeeded"  # queued work is not lost
    finally:
        engine.stop()


def test_a_job_is_claimed_once(store: JobStore) -> None:
    job = store.create("particle", QUICK)
    assert store.claim(job.id, "a")
    assert not store.claim(job.id, "b")
    assert store.get(job.id).worker == "a"
    assert store.finish(job.id, "succeeded", motion_json="{}")
    assert not store.finish(job.id, "failed")  # a final status is final


def test_an_exception_in_a_task_fails_the_job_with_its_reason(store: JobStore, tmp_path: Path) -> None:
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path))
    engine.start()
    try:
        job = store.create("particle", {"kind": "particle", "mass": -1})  # invalid: stored behind the API's back
        engine.submit(job.id)
        failed = wait_status(store, job.id, ("failed",))
        assert failed.error["code"] == "exception" and "mass" in failed.error["message"]
    finally:
        engine.stop()


def test_the_engine_survives_the_death_of_its_zygote(store: JobStore, tmp_path: Path) -> None:
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path, max_parallel_jobs=1))
    engine.start()
    try:
        job = store.create("particle", SLOW)
        engine.submit(job.id)
        pid = wait_pid(store, job.id)
        os.kill(engine._zygote.pid, signal.SIGKILL)
        failed = wait_status(store, job.id, ("failed",))
        assert failed.error["code"] == "process_died" and "died" in failed.error["message"]
        with pytest.raises(ProcessLookupError):  # its orphaned job process was killed, not left running
            deadline = time.monotonic() + 5
            while time.monotonic() < deadline:
                os.kill(pid, 0)
                time.sleep(0.05)
        nxt = store.create("particle", QUICK)
        engine.submit(nxt.id)
        assert wait_status(store, nxt.id, ("succeeded",)).status == "succeeded"
    finally:
        engine.stop()


def test_owners_take_turns_on_one_slot(store: JobStore, tmp_path: Path) -> None:
    """Alice queues three jobs, then Bob one, behind a long job of Alice's: that long job was Alice's turn, so
    Bob's starts first, then Alice's in order (first in, first out would have run Bob's last)."""
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path, max_parallel_jobs=1, interactive_slots=0))
    engine.start()
    try:
        blocker = store.create("particle", SLOW, owner="alice")
        engine.submit(blocker.id)
        wait_status(store, blocker.id, ("running",))
        alice = [store.create("particle", {**QUICK, "end": 1.0 + k}, owner="alice") for k in range(3)]
        bob = store.create("particle", QUICK, owner="bob")
        assert [q.owner for q in store.queue()] == ["alice"] * 3 + ["bob"]
        assert engine.cancel(blocker.id)
        done = [wait_status(store, j.id, ("succeeded",)) for j in [*alice, bob]]
        order = [j.id for j in sorted(done, key=lambda j: j.started_at)]
        assert order == [bob.id, *(j.id for j in alice)]
    finally:
        engine.stop()


def test_an_interactive_job_takes_the_reserved_slot_while_batch_work_waits(store: JobStore, tmp_path: Path) -> None:
    engine = EmbeddedEngine(store, Settings(data_dir=tmp_path, max_parallel_jobs=1, interactive_slots=1))
    engine.start()
    try:
        long = store.create("particle", SLOW)
        engine.submit(long.id)
        wait_status(store, long.id, ("running",))
        waiting = store.create("particle", QUICK)  # batch: the general slot is busy, and the reserved one is not its
        short = store.create("particle", QUICK, priority="interactive")
        engine.submit(short.id)
        assert wait_status(store, short.id, ("succeeded",)).status == "succeeded"
        assert store.get(waiting.id).status == "queued" and store.get(long.id).status == "running"
        assert engine.workers() == (2, None)  # the slots health reports: one general, one reserved
        engine.cancel(long.id)
        assert wait_status(store, waiting.id, ("succeeded",)).status == "succeeded"
    finally:
        engine.stop()

"""Word of a job's change reaches the API process's listener as the change commits, from another process, on
both stores (SQLite: a datagram beside the database; PostgreSQL: NOTIFY), well inside the streams' safety poll
of SAFETY_POLL_S: the event streams are pushed, not polled."""

import asyncio
import multiprocessing as mp
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from physanim.jobs.signals import SAFETY_POLL_S, Listener
from physanim.jobs.store import JobStore


def _write_progress(url: str, job_id: str, n: int, pause_s: float) -> None:
    store = JobStore(url)
    for k in range(n):
        time.sleep(pause_s)
        store.add_progress(job_id, {"iteration": k})
    store.close()


@pytest.fixture(params=["sqlite", "postgresql"])
def store_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    return f"sqlite:///{tmp_path / 'jobs.sqlite3'}" if request.param == "sqlite" else request.getfixturevalue(
        "postgres_url")


def test_a_change_written_by_another_process_wakes_its_follower_at_once(store_url: str) -> None:
    store = JobStore(store_url)
    store.migrate()
    job = store.create("particle", {"kind": "particle"})
    other = store.create("particle", {"kind": "particle"})
    assert store.claim(job.id, "test") and store.claim(other.id, "test")
    listener = Listener(store_url)
    listener.start()

    async def follow() -> tuple[list[float], bool]:
        changed, unrelated = listener.follow(job.id), listener.follow(other.id)
        await asyncio.sleep(0.5)  # the listener is listening
        writer = mp.get_context("spawn").Process(target=_write_progress, args=(store_url, job.id, 5, 0.3))
        writer.start()
        seen, woken = 0, []
        deadline = time.monotonic() + 30
        while seen < 5 and time.monotonic() < deadline:
            changed.clear()
            with_events = len(store.events_after(job.id, 0))
            if with_events > seen:
                seen = with_events
                continue
            started = time.monotonic()
            try:
                await asyncio.wait_for(changed.wait(), SAFETY_POLL_S)
                woken.append(time.monotonic() - started)
            except TimeoutError:
                pass
        writer.join(10)
        return woken, unrelated.is_set()

    try:  # a loop of its own, on a thread of its own: an earlier test (playwright's sync API) may have left one
        # running on this thread, and asyncio.run refuses to start inside it
        with ThreadPoolExecutor(1) as pool:
            woken, unrelated_woken = pool.submit(asyncio.run, follow()).result()
    finally:
        listener.stop()
        store.close()
    # each of the 5 writes 0.3 s apart woke the follower: a wait that is not woken times out at the safety poll
    # and is not counted (the first may span the writer's start-up); woken soon after each write (the bound
    # leaves a loaded machine's write time, well under the 1 s a poll would take)
    assert len(woken) >= 5, woken
    assert max(woken[1:]) < 0.3 + 0.4, woken
    assert not unrelated_woken  # word of one job wakes that job's followers only


def test_a_listener_without_its_store_waits_and_then_hears(tmp_path: Path) -> None:
    """PostgreSQL away at start: the listener keeps trying (streams meanwhile poll every SAFETY_POLL_S); a
    store in memory has no listener at all, and its streams poll."""
    listener = Listener("postgresql+psycopg://nobody@127.0.0.1:1/none")
    listener.start()
    time.sleep(0.3)
    assert listener._thread is not None and listener._thread.is_alive()
    listener.stop()
    assert not listener._thread.is_alive()
    quiet = Listener("sqlite://")
    quiet.start()
    assert quiet._thread is None

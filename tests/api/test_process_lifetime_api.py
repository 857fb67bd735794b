"""No process of a job outlives its job (issue 20): a SIGKILL of the embedded server takes its zygote, the
running job's process and that job's rollout workers with it (they lived on as orphans, writing progress
into the job marked interrupted); on restart the job is interrupted and gets no more progress."""

import os
import signal
import subprocess
import time

import httpx
from support import alive
from support import wait_for_job as wait_for

from physanim.jobs.store import JobStore

# a tune job with a pool of rollout workers, long enough to be killed in the middle
TUNE = {"kind": "tune", "duration": 5.0, "processes": 2, "cma": {"generations": 200, "population": 8, "seed": 1}}


def children(pid: int) -> list[int]:
    done = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    return [int(p) for p in done.stdout.split()]


def test_a_killed_server_takes_its_job_processes_with_it(server_factory, tmp_path) -> None:  # noqa: ANN001
    server = server_factory(tmp_path)
    with httpx.Client(base_url=server.url, timeout=30) as client:
        job = client.post("/api/jobs", json=TUNE).json()
        wait_for(client, job["id"], lambda j: (j["progress"] or {}).get("iteration", 0) >= 1, timeout=180)
    store = JobStore(f"sqlite:///{tmp_path / 'physanim.sqlite3'}")
    process = store.get(job["id"]).pid
    workers = children(process)
    zygotes = [p for p in children(server.process.pid) if process in children(p)]
    assert len(workers) == 2 and len(zygotes) == 1, (workers, zygotes)
    os.kill(server.process.pid, signal.SIGKILL)
    server.process.wait(timeout=10)
    deadline = time.monotonic() + 10
    while any(alive(p) for p in [process, *workers, *zygotes]) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [p for p in [process, *workers, *zygotes] if alive(p)], "a job's process outlived the server"

    server = server_factory(tmp_path)
    with httpx.Client(base_url=server.url, timeout=30) as client:
        assert client.get(f"/api/jobs/{job['id']}").json()["status"] == "failed"
        events = len(store.events_after(job["id"], 0))
        time.sleep(1.0)
        assert len(store.events_after(job["id"], 0)) == events  # nobody writes into it any more
    store.close()

"""A stop of `physanim serve` with an event stream open on a running job: the server exits within seconds
(issue 20: it took 21 s, waiting for the stream), and the job is not lost (the embedded engine puts it back
in the queue for the next start)."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
from support import REPO, free_port

from physanim.jobs.store import JobStore

# a new solver structure (600 steps): the job spends its first tens of seconds building, `running`
BUILDING = {"kind": "jump", "model": "luxo", "target": {"x": 0.35}, "steps": 600}


def test_a_stop_with_an_open_event_stream_exits_within_seconds(tmp_path: Path) -> None:
    port = free_port()
    log = open(tmp_path / "server.log", "ab")  # noqa: SIM115
    server = subprocess.Popen([sys.executable, "-m", "physanim.cli", "serve", "--port", str(port)], cwd=REPO,
                              env={**os.environ, "PHYSANIM_DATA_DIR": str(tmp_path)}, stdout=log,
                              stderr=subprocess.STDOUT, start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.2)
        job = httpx.post(f"{url}/api/jobs", json=BUILDING, timeout=30).json()
        received: list[str] = []

        def listen() -> None:
            try:
                with httpx.stream("GET", f"{url}/api/jobs/{job['id']}/events", timeout=60) as stream:
                    for line in stream.iter_lines():
                        received.append(line)
            except httpx.HTTPError:
                pass
        listener = threading.Thread(target=listen, daemon=True)
        listener.start()
        while not any(line.startswith("event: job") for line in received):  # the stream is open and serving
            time.sleep(0.1)
        assert httpx.get(f"{url}/api/jobs/{job['id']}", timeout=10).json()["status"] == "running"
        stopped = time.monotonic()
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=20)
        took = time.monotonic() - stopped
        listener.join(timeout=5)
        assert took < 8, f"the server took {took:.1f} s to stop"
        assert not listener.is_alive()  # the stream was closed, not left hanging
    finally:
        if server.poll() is None:
            os.killpg(server.pid, signal.SIGKILL)
        log.close()
    store = JobStore(f"sqlite:///{tmp_path / 'physanim.sqlite3'}")
    try:
        assert store.get(job["id"]).status == "queued"
    finally:
        store.close()
    text = (tmp_path / "server.log").read_text(errors="replace")
    assert "Traceback" not in text.split("Shutting down")[0]  # nothing crashed before the stop

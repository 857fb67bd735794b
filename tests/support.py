"""Test support: a real uvicorn server on a free loopback port, workers, process control, a synthetic Motion."""

import os
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import httpx
import numpy as np

REPO = Path(__file__).resolve().parents[1]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class LiveServer:
    url: str
    data_dir: Path
    process: subprocess.Popen

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()  # a graceful stop, as an operator's Ctrl+C
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


# A start is 1-3 s on a quiet machine, but 28 s was seen at load 17 (imports, the zygote's first fork);
# this bounds a server that never comes up, it measures nothing.
START_S = 120.0


def start_server(data_dir: Path, **env: str) -> LiveServer:
    port = free_port()
    environment = {**os.environ, "PHYSANIM_DATA_DIR": str(data_dir), **env}
    log = open(data_dir / f"server-{port}.log", "ab")  # noqa: SIM115 (lives as long as the server)
    process = subprocess.Popen(
        [sys.executable, "-m", "uvicorn", "physanim.api.app:create_app", "--factory",
         "--host", "127.0.0.1", "--port", str(port)],
        cwd=REPO, env=environment, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + START_S
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"server exited early: {(data_dir / f'server-{port}.log').read_text()[-2000:]}")
        try:
            if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                return LiveServer(url=url, data_dir=data_dir, process=process)
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    process.kill()
    raise RuntimeError(f"server did not answer /api/health within {START_S:g} s")


def start_worker(env: dict[str, str], log_path: Path, *args: str) -> subprocess.Popen:
    log = open(log_path, "ab")  # noqa: SIM115 (lives as long as the worker)
    return subprocess.Popen([sys.executable, "-m", "physanim.cli", "worker", *args], cwd=REPO,
                            env={**os.environ, **env}, stdout=log, stderr=subprocess.STDOUT)


def stop_process(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


# -- following jobs over the API

FINAL = ("succeeded", "infeasible", "failed", "cancelled")


def read_events(url: str, timeout: float = 120) -> list[tuple[str, dict]]:
    """All server-sent events of a job's stream, as (event name, data), until the server closes it."""
    import json

    events, kind = [], None
    with httpx.stream("GET", url, timeout=timeout) as response:
        assert response.status_code == 200
        assert response.headers["content-type"].startswith("text/event-stream")
        for line in response.iter_lines():
            if line.startswith("event: "):
                kind = line[len("event: "):]
            elif line.startswith("data: "):
                events.append((kind, json.loads(line[len("data: "):])))
    return events


def wait_for_job(client: httpx.Client, job_id: str, until: tuple[str, ...] | Callable[[dict], bool] = FINAL,
                 timeout: float = 120, headers: dict[str, str] | None = None) -> dict:
    """Poll a job until its status is one of `until` (or `until(job)` holds); fail after `timeout` s."""
    done = until if callable(until) else (lambda job: job["status"] in until)
    deadline = time.monotonic() + timeout
    while True:
        job = client.get(f"/api/jobs/{job_id}", headers=headers).json()
        if done(job):
            return job
        assert time.monotonic() < deadline, f"job {job_id} did not get there in {timeout} s: {job}"
        time.sleep(0.05)


def synthetic_motion(n: int = 50) -> dict:
    """A small Motion with every field a packed Motion carries (contacts too) and a solver_state."""
    t = np.linspace(0, 1, n)
    return {
        "kind": "test", "times": t.tolist(),
        "coordinates": {"x": np.sin(t).tolist(), "knee": (t / 3).tolist()},
        "forces": {"f": np.cos(t).tolist(), "contact:toe:normal": (9.81 * t).tolist()},
        "bodies": {"a": {"position": np.c_[t, t * 2, -t].tolist(), "quaternion": [[1.0, 0.0, 0.0, 0.0]] * n}},
        "contacts": {"toe": {"body": "a", "position": np.c_[t, 0 * t, 0 * t].tolist()}},
        "model": {"name": "m", "bodies": [{"name": "a", "geometry": []}]},
        "solver": {"name": "none", "status": "succeeded", "return_status": "-", "iterations": 0, "wall_time_s": 0.0},
        "validity": {}, "handles": [{"name": "h", "label": "", "position": [1.0, 2.0, 3.0], "bind": {"x": "end"}}],
        "violated_constraints": [], "solver_state": {"x": list(range(1000))},
    }


def alive(pid: int) -> bool:
    """A process that exists and is not a zombie (a killed child its parent has not reaped yet)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False

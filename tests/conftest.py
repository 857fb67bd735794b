"""Shared fixtures: a real uvicorn server on a free loopback port, with its own data directory."""

import os
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest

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


def start_server(data_dir: Path, **env: str) -> LiveServer:
    port = free_port()
    environment = {**os.environ, "PHYSANIM_DATA_DIR": str(data_dir), **env}
    log = open(data_dir / f"server-{port}.log", "ab")  # noqa: SIM115 (lives as long as the server)
    process = subprocess.Popen(
        [sys.executable, "-m", "uvicorn", "physanim.api.app:create_app", "--factory",
         "--host", "127.0.0.1", "--port", str(port)],
        cwd=REPO, env=environment, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 30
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
    raise RuntimeError("server did not answer /api/health within 30 s")


@pytest.fixture
def server_factory(tmp_path: Path) -> Iterator[Callable[..., LiveServer]]:
    """Start servers on demand (same data_dir for a restart); all are stopped at teardown."""
    started: list[LiveServer] = []

    def factory(data_dir: Path | None = None, **env: str) -> LiveServer:
        directory = data_dir or tmp_path
        directory.mkdir(parents=True, exist_ok=True)
        server = start_server(directory, **env)
        started.append(server)
        return server

    yield factory
    for server in started:
        server.stop()


@pytest.fixture
def live_server(server_factory: Callable[..., LiveServer]) -> LiveServer:
    return server_factory()

"""Shared fixtures: servers, workers and the services the rq engine needs."""

import os
import shutil
import signal
import subprocess
import time
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
from support import LiveServer, free_port, start_server, start_worker, stop_process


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


@pytest.fixture(scope="module")
def shared_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    """One server for the tests of a module that need no empty store of their own (bad input, a job's own
    reads, counts taken before and after): a start costs seconds, and a module had one per test."""
    server = start_server(tmp_path_factory.mktemp("shared-server"))
    yield server
    server.stop()


# -- services for the rq engine: a throwaway Redis, a fresh PostgreSQL database per test


@pytest.fixture(scope="session")
def redis_url(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A throwaway redis-server on a free port, stopped by its pid at the end of the session."""
    exe = shutil.which("redis-server") or "/usr/bin/redis-server"
    if not Path(exe).exists():
        pytest.fail("redis-server is missing: `make test` installs it (Debian package redis-server)")
    port = free_port()
    directory = tmp_path_factory.mktemp("redis")
    process = subprocess.Popen([exe, "--port", str(port), "--bind", "127.0.0.1", "--save", "", "--appendonly", "no",
                                "--dir", str(directory)], stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    url = f"redis://127.0.0.1:{port}/0"
    import redis

    client = redis.Redis.from_url(url)
    deadline = time.monotonic() + 10
    while True:
        try:
            client.ping()
            break
        except redis.ConnectionError:
            if time.monotonic() > deadline:
                process.kill()
                raise
            time.sleep(0.05)
    yield url
    os.kill(process.pid, signal.SIGTERM)
    process.wait(timeout=10)


@pytest.fixture
def postgres_url() -> Iterator[str]:
    """A fresh database on the PostgreSQL named by PHYSANIM_TEST_POSTGRES_URL (set by .ci/run)."""
    base = os.environ.get("PHYSANIM_TEST_POSTGRES_URL")
    if not base:
        pytest.skip("PHYSANIM_TEST_POSTGRES_URL is not set (.ci/run sets it)")
    import psycopg
    from sqlalchemy.engine import make_url

    url = make_url(base)
    name = f"physanim_test_{uuid.uuid4().hex[:12]}"
    admin = url.set(drivername="postgresql").render_as_string(hide_password=False)
    with psycopg.connect(admin, autocommit=True) as connection:
        connection.execute(f'CREATE DATABASE "{name}"')
    yield url.set(database=name).render_as_string(hide_password=False)
    with psycopg.connect(admin, autocommit=True) as connection:
        connection.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


@dataclass
class Deployment:
    """A running physanim: one API server and, for the rq engine, its workers."""

    engine: str
    env: dict[str, str]
    data_dir: Path
    server: LiveServer
    workers: list[subprocess.Popen]

    @property
    def url(self) -> str:
        return self.server.url

    @property
    def database_url(self) -> str:
        return self.env.get("PHYSANIM_DATABASE_URL") or f"sqlite:///{self.data_dir / 'physanim.sqlite3'}"

    def stop(self) -> None:
        self.server.stop()
        for worker in self.workers:
            stop_process(worker)


@pytest.fixture(params=["embedded", "rq"])
def deployment_factory(request: pytest.FixtureRequest, tmp_path: Path,
                       server_factory: Callable[..., LiveServer]) -> Iterator[Callable[..., Deployment]]:
    """Start a deployment of the parametrized engine (again, for a restart, over the same store)."""
    engine = request.param
    env = {"PHYSANIM_ENGINE": engine, "PHYSANIM_CANCEL_GRACE_S": "1.0"}
    if engine == "rq":
        env |= {"PHYSANIM_REDIS_URL": request.getfixturevalue("redis_url"),
                "PHYSANIM_DATABASE_URL": request.getfixturevalue("postgres_url"),
                "PHYSANIM_QUEUE_NAME": f"test-{uuid.uuid4().hex[:8]}",
                "PHYSANIM_HEARTBEAT_S": "1.0"}
    workers: list[subprocess.Popen] = []

    def factory(n_workers: int = 1, **extra: str) -> Deployment:
        environment = {**env, **extra}
        server = server_factory(tmp_path, **environment)
        started = []
        if engine == "rq":
            started = [start_worker(environment, tmp_path / f"worker-{len(workers) + k}.log") for k in range(n_workers)]
            workers.extend(started)
        return Deployment(engine=engine, env=environment, data_dir=tmp_path, server=server, workers=started)

    yield factory
    for worker in workers:
        stop_process(worker)

"""Faults said in words (rq engine, a real server): health is a 503 `degraded` naming what is down (Redis,
the job store, every worker), reports the queue (depth, the oldest job's wait) and the live workers, and
is `ok` again on its own once the service is back; while Redis is away, cancelling a queued job still
cancels it; while the database is away, the job routes answer 503 with a sentence, never 500."""

import shutil
import subprocess
import time
import uuid
from pathlib import Path

import httpx
import psycopg
import pytest
from sqlalchemy.engine import make_url
from support import free_port, start_worker, stop_process
from support import wait_for_job as wait_for

from physanim.jobs.store import JobStore

QUICK = {"kind": "particle", "steps": 60, "end": 1.0}


def start_redis(port: int, directory: Path) -> subprocess.Popen:
    exe = shutil.which("redis-server") or "/usr/bin/redis-server"
    process = subprocess.Popen([exe, "--port", str(port), "--bind", "127.0.0.1", "--save", "", "--appendonly", "no",
                                "--dir", str(directory)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 10
    import redis
    while time.monotonic() < deadline:
        try:
            redis.Redis(port=port).ping()
            return process
        except redis.ConnectionError:
            time.sleep(0.05)
    raise RuntimeError("redis-server did not start")


def check_worker(env: dict[str, str]) -> int:
    """`physanim worker --check`, the worker container's health check."""
    import os
    import sys
    return subprocess.run([sys.executable, "-m", "physanim.cli", "worker", "--check"], env={**os.environ, **env},
                          capture_output=True, timeout=60).returncode


def alive(pid: int) -> bool:
    import os
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as stat:  # a zombie is dead: only its exit status is left
        return stat.read().split()[2] != "Z"


def until(check, timeout: float = 30.0):  # noqa: ANN001, ANN201
    deadline = time.monotonic() + timeout
    while True:
        value = check()
        if value or time.monotonic() > deadline:
            return value
        time.sleep(0.2)


@pytest.fixture
def rq_env(postgres_url: str) -> dict[str, str]:
    return {"PHYSANIM_ENGINE": "rq", "PHYSANIM_DATABASE_URL": postgres_url, "PHYSANIM_HEARTBEAT_S": "1.0",
            "PHYSANIM_QUEUE_NAME": f"faults-{uuid.uuid4().hex[:8]}"}


def test_health_names_a_missing_worker_and_redis_away_and_recovers(server_factory, rq_env, tmp_path) -> None:  # noqa: ANN001
    port = free_port()
    redis_process = start_redis(port, tmp_path)
    env = {**rq_env, "PHYSANIM_REDIS_URL": f"redis://127.0.0.1:{port}/0"}
    server = server_factory(**env)
    worker = None
    try:
        with httpx.Client(base_url=server.url, timeout=30) as client:
            job = client.post("/api/jobs", json=QUICK).json()
            health = client.get("/api/health")
            assert health.status_code == 503, health.json()
            report = health.json()
            assert report["status"] == "degraded" and report["workers"] == 0 and report["queued_jobs"] == 1
            assert "no worker is running: 1 queued jobs wait" in report["problems"][0]
            assert report["oldest_queued_s"] >= 0

            worker = start_worker(env, tmp_path / "worker.log")
            assert wait_for(client, job["id"], ("succeeded",), timeout=60)["status"] == "succeeded"
            ok = until(lambda: client.get("/api/health").json()["status"] == "ok")
            assert ok and client.get("/api/health").json()["workers"] == 1

            redis_process.terminate()
            redis_process.wait(timeout=10)
            down = client.get("/api/health")
            assert down.status_code == 503 and "Redis (the job queue) is unavailable" in down.json()["problems"][0]
            queued = client.post("/api/jobs", json=QUICK)  # stored; queued again once Redis is back
            assert queued.status_code == 202
            assert client.post(f"/api/jobs/{queued.json()['id']}/cancel").json()["status"] == "cancelled"

            redis_process = start_redis(port, tmp_path)
            assert until(lambda: client.get("/api/health").status_code == 200, timeout=60), \
                client.get("/api/health").json()
    finally:
        if worker is not None:
            stop_process(worker)
        redis_process.terminate()
        redis_process.wait(timeout=10)


def test_the_database_away_is_a_503_in_words(server_factory, rq_env, redis_url, tmp_path) -> None:  # noqa: ANN001
    server = server_factory(**rq_env, PHYSANIM_REDIS_URL=redis_url)
    with httpx.Client(base_url=server.url, timeout=30) as client:
        assert client.get("/api/jobs").status_code == 200
        url = make_url(rq_env["PHYSANIM_DATABASE_URL"])
        admin = url.set(drivername="postgresql", database="postgres").render_as_string(hide_password=False)
        with psycopg.connect(admin, autocommit=True) as connection:
            connection.execute(f'DROP DATABASE "{url.database}" WITH (FORCE)')
        listing = client.get("/api/jobs")
        assert listing.status_code == 503 and "job store is unavailable" in listing.json()["detail"]
        assert listing.headers["Retry-After"] == "5"
        health = client.get("/api/health")
        assert health.status_code == 503 and "the job store is unavailable" in health.json()["problems"][0]
        with psycopg.connect(admin, autocommit=True) as connection:  # the fixture drops it again
            connection.execute(f'CREATE DATABASE "{url.database}"')


SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}


def test_a_worker_waits_for_the_schema_and_survives_a_redis_restart(server_factory, rq_env, tmp_path) -> None:  # noqa: ANN001
    """The worker starts before the schema exists (a fresh database, nobody migrated it yet): it waits, saying
    so, and takes jobs once the API has migrated. Redis restarted under it: the job it was running ends as
    worker_lost (its heartbeat went with Redis), the worker stays alive and takes the next job."""
    port = free_port()
    redis_process = start_redis(port, tmp_path)
    env = {**rq_env, "PHYSANIM_REDIS_URL": f"redis://127.0.0.1:{port}/0"}
    log = tmp_path / "worker.log"
    assert check_worker(env) == 1  # nothing runs yet: the container's health check says unhealthy
    worker = start_worker(env, log)
    try:
        assert until(lambda: "waiting for the job store and its schema" in log.read_text(), timeout=60), \
            log.read_text()[-2000:]
        assert worker.poll() is None
        server = server_factory(**env)  # migrates the store at start-up
        with httpx.Client(base_url=server.url, timeout=30) as client:
            job = client.post("/api/jobs", json=QUICK).json()
            assert wait_for(client, job["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
            assert check_worker(env) == 0  # the health check sees this host's worker heartbeating

            running = client.post("/api/jobs", json=SLOW).json()
            wait_for(client, running["id"], lambda j: j["progress"] is not None, timeout=60)
            redis_process.terminate()
            redis_process.wait(timeout=10)
            time.sleep(1.0)
            redis_process = start_redis(port, tmp_path)
            lost = wait_for(client, running["id"], lambda j: j["status"] not in ("queued", "running"), timeout=60)
            assert lost["status"] == "failed" and lost["error"]["code"] == "worker_lost", lost
            assert "Traceback" not in lost["error"]["message"]
            store = JobStore(env["PHYSANIM_DATABASE_URL"])
            horse = store.get(running["id"]).pid
            store.close()
            assert horse and until(lambda: not alive(horse), timeout=30), "the job's work-horse outlived its job"
            assert worker.poll() is None, log.read_text()[-2000:]  # it did not exit
            after = client.post("/api/jobs", json=QUICK).json()
            assert wait_for(client, after["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
            assert "lost Redis" in log.read_text() or "could not connect to Redis" in log.read_text()
    finally:
        stop_process(worker)
        redis_process.terminate()
        redis_process.wait(timeout=10)

"""Jobs through each engine: 200 particle jobs from 20 concurrent clients (one process each, each its own
owner with its own API key: keys required, the per-owner limits at their defaults), 2 job slots/workers.

Run: .venv/bin/python bench/jobs_bench.py [--jobs 200 --clients 20 --workers 2]
The rq engine needs PostgreSQL (PHYSANIM_TEST_POSTGRES_URL, default the local test database; a
fresh database is made and dropped) and starts its own throwaway Redis. Loopback only; bounded.
Prints JSON and a table: enqueue latency (POST /api/jobs), job start latency (claimed minus
created), throughput, whether every job finished exactly once, and a short job's wait while long
jobs hold every general slot (the priority classes: embedded, the reserved interactive slot; rq, one
worker started with --interactive-only beside the others).
"""

import argparse
import json
import multiprocessing
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import uuid
from concurrent.futures import ProcessPoolExecutor
from datetime import datetime
from pathlib import Path

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support import free_port, start_server, start_worker, stop_process  # noqa: E402

from physanim.jobs.store import JobStore  # noqa: E402

SPEC = {"kind": "particle", "steps": 60, "end": 1.0}  # interactive by default (at most 5000 steps)
LONG = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}  # batch, ~minutes


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def wait_for_idle_workers(redis_url: str, n: int, timeout: float = 60.0) -> None:
    """Until n RQ workers have registered and wait for work (a worker imports casadi and the tasks first)."""
    from redis import Redis
    from rq import Worker

    connection = Redis.from_url(redis_url)
    deadline = time.monotonic() + timeout
    while sum(1 for w in Worker.all(connection=connection) if w.get_state() == "idle") < n:
        if time.monotonic() > deadline:
            raise RuntimeError(f"{n} workers did not come up in {timeout:g} s")
        time.sleep(0.1)
    connection.close()


def client_session(args: tuple[str, int, int, int, float, str | None]) -> tuple[list[str], list[float], float]:
    """One client, in its own process as a real client would be (20 client threads in one process would
    measure their own GIL): a kept-alive connection, its share of the jobs sent one after another."""
    url, c, n_jobs, n_clients, pace_s, key = args
    made, latencies = [], []
    # Paced clients are independent people: they start at spread-out moments, not all at once
    # (in step, 20 clients make a burst of 20 every pace_s, and the p99 is that burst's queue).
    time.sleep(pace_s * c / n_clients)
    headers = {"Authorization": f"Bearer {key}"} if key else {}
    with httpx.Client(base_url=url, timeout=30, headers=headers) as client:
        # One untimed request first: this client's connection, and a server connection to the store
        # (the pool grows as clients arrive); reported apart as the first-request latency.
        started = time.perf_counter()
        client.get("/api/jobs", params={"limit": 1}).raise_for_status()
        first = time.perf_counter() - started
        for k in range(c, n_jobs, n_clients):
            started = time.perf_counter()
            response = client.post("/api/jobs", json={**SPEC, "end": 1.0 + k / n_jobs})
            latencies.append(time.perf_counter() - started)
            response.raise_for_status()
            made.append(response.json()["id"])
            time.sleep(pace_s)
    return made, latencies, first


def owners_keys(env: dict[str, str], data_dir: Path, n: int) -> tuple[str, list[str]]:
    """An admin key and one key per client (owner client-<k>), made in the store the server will use."""
    store = JobStore(database_url(env, data_dir))
    store.migrate()
    try:
        return store.add_key("bench-admin", admin=True)[1], [store.add_key(f"client-{k}")[1] for k in range(n)]
    finally:
        store.close()


def database_url(env: dict[str, str], data_dir: Path) -> str:
    return env.get("PHYSANIM_DATABASE_URL") or f"sqlite:///{data_dir / 'physanim.sqlite3'}"


def run(engine: str, env: dict[str, str], n_jobs: int, n_clients: int, n_workers: int, data_dir: Path,
        pace_s: float = 0.0) -> dict:
    """All jobs from n_clients threads; each client waits pace_s between its requests (0: a burst, every
    client as fast as it can: latency is then mostly the queue, n_clients x the service time)."""
    admin, keys = owners_keys(env, data_dir, n_clients)
    server = start_server(data_dir, **env)
    workers = [start_worker(env, data_dir / f"worker-{k}.log") for k in range(n_workers)] if engine == "rq" else []
    if workers:  # workers up (casadi and the tasks imported) and listening before the clock starts
        wait_for_idle_workers(env["PHYSANIM_REDIS_URL"], n_workers)
    with httpx.Client(base_url=server.url, timeout=30, headers={"Authorization": f"Bearer {admin}"}) as client:
        client.get("/api/jobs", params={"limit": 1}).raise_for_status()  # the server's store connected
        # and each job slot has run a first job: a fresh worker's first job costs more than the next
        # (its solver is built, its connections opened), which is start-up, not the service running
        warm = [client.post("/api/jobs", json=SPEC).json()["id"] for _ in range(n_workers)]
        deadline = time.monotonic() + 60
        while not all(client.get(f"/api/jobs/{j}").json()["status"] == "succeeded" for j in warm):
            if time.monotonic() > deadline:
                raise RuntimeError("the warm-up jobs did not finish")
            time.sleep(0.05)
    try:
        with ProcessPoolExecutor(n_clients, mp_context=multiprocessing.get_context("fork")) as pool:
            list(pool.map(time.sleep, [0.0] * n_clients))  # every client process up before the clock starts
            wall = time.perf_counter()
            sessions = list(pool.map(client_session, [(server.url, c, n_jobs, n_clients, pace_s, keys[c])
                                                      for c in range(n_clients)]))
        ids = [job_id for made, _, _ in sessions for job_id in made]
        latencies = [t for _, measured, _ in sessions for t in measured]
        first_requests = [first for _, _, first in sessions]
        deadline = time.monotonic() + 300
        with httpx.Client(base_url=server.url, timeout=30, headers={"Authorization": f"Bearer {admin}"}) as client:
            while time.monotonic() < deadline:
                page = client.get("/api/jobs", params={"limit": 1}).json()
                running = client.get("/api/health").json()["running_jobs"]
                store = JobStore(database_url(env, data_dir))
                done = sum(1 for j in ids if (job := store.get(j)) is not None and job.finished)
                if done == len(ids):
                    break
                store.close()
                time.sleep(0.2)
            del page, running
        wall = time.perf_counter() - wall
        jobs = [store.get(j) for j in ids]
        starts = [(j.started_at - j.created_at).total_seconds() for j in jobs if j.started_at]
        runs = [sum(1 for _, kind, data in store.events_after(j, 0) if kind == "progress" and data["iteration"] == 0)
                for j in ids]
        finished_at = max(j.finished_at for j in jobs if j.finished_at)
        first = min(j.created_at for j in jobs)
        store.close()
        return {
            "engine": engine, "mode": f"paced {pace_s:g} s" if pace_s else "burst",
            "jobs": n_jobs, "clients": n_clients, "workers": n_workers,
            "succeeded": sum(1 for j in jobs if j.status == "succeeded"),
            "lost": sum(1 for j in jobs if not j.finished), "ran_twice": sum(1 for r in runs if r > 1),
            "enqueue_p50_ms": 1e3 * statistics.median(latencies), "enqueue_p99_ms": 1e3 * percentile(latencies, 0.99),
            "first_request_max_ms": 1e3 * max(first_requests),
            "start_p50_ms": 1e3 * statistics.median(starts), "start_min_ms": 1e3 * min(starts),
            "throughput_jobs_per_s": n_jobs / (finished_at - first).total_seconds(),
            "wall_s": wall,
        }
    finally:
        server.stop()
        for worker in workers:
            stop_process(worker)


def start_start_latency(engine: str, env: dict[str, str], data_dir: Path, n: int = 10) -> float:
    """Job start latency on an idle engine (one job at a time, nothing queued ahead): median ms."""
    admin, _ = owners_keys(env, data_dir, 0)
    server = start_server(data_dir, **env)
    workers = [start_worker(env, data_dir / "idle-worker.log")] if engine == "rq" else []
    time.sleep(1.0 if workers else 0.0)
    samples = []
    try:
        with httpx.Client(base_url=server.url, timeout=30, headers={"Authorization": f"Bearer {admin}"}) as client:
            for k in range(n + 1):
                job = client.post("/api/jobs", json={**SPEC, "end": 2.0 + k}).json()
                while (job := client.get(f"/api/jobs/{job['id']}").json())["status"] in ("queued", "running"):
                    time.sleep(0.02)
                if k:  # the first job also starts the forkserver; steady state is what we measure
                    created, started = (datetime.fromisoformat(job[f]) for f in ("created_at", "started_at"))
                    samples.append((started - created).total_seconds() * 1e3)
    finally:
        server.stop()
        for worker in workers:
            stop_process(worker)
    return statistics.median(samples)


def short_behind_long(engine: str, env: dict[str, str], data_dir: Path, n_workers: int, n: int = 10) -> dict:
    """Long batch jobs hold every general slot (n_workers of them, minutes each); then n short particle jobs,
    one after another, from another owner: how long each waits to start (started minus created)."""
    admin, (patient, hurried) = owners_keys(env, data_dir, 2)
    server = start_server(data_dir, **env)
    workers = [start_worker(env, data_dir / f"long-worker-{k}.log") for k in range(n_workers)] if engine == "rq" \
        else []
    if workers:
        workers.append(start_worker(env, data_dir / "interactive-worker.log", "--interactive-only"))
        wait_for_idle_workers(env["PHYSANIM_REDIS_URL"], n_workers + 1)
    waits = []
    try:
        with httpx.Client(base_url=server.url, timeout=30) as client:
            as_ = lambda key: {"Authorization": f"Bearer {key}"}  # noqa: E731
            longs = [client.post("/api/jobs", json={**LONG, "end": 2.0 + k / 10}, headers=as_(patient)).json()
                     for k in range(n_workers)]
            deadline = time.monotonic() + 120
            while not all(client.get(f"/api/jobs/{j['id']}", headers=as_(patient)).json()["status"] == "running"
                          for j in longs):
                if time.monotonic() > deadline:
                    raise RuntimeError("the long jobs did not start")
                time.sleep(0.05)
            for k in range(n + 1):
                job = client.post("/api/jobs", json={**SPEC, "end": 3.0 + k}, headers=as_(hurried)).json()
                while (job := client.get(f"/api/jobs/{job['id']}", headers=as_(hurried)).json())["status"] in (
                        "queued", "running"):
                    time.sleep(0.02)
                if k:  # the first also warms the slot
                    created, started = (datetime.fromisoformat(job[f]) for f in ("created_at", "started_at"))
                    waits.append((started - created).total_seconds() * 1e3)
            still = [client.get(f"/api/jobs/{j['id']}", headers=as_(patient)).json()["status"] for j in longs]
            for j in longs:
                client.post(f"/api/jobs/{j['id']}/cancel", headers=as_(admin))
    finally:
        server.stop()
        for worker in workers:
            stop_process(worker)
    return {"engine": engine, "short_jobs": n, "short_wait_p50_ms": statistics.median(waits),
            "short_wait_max_ms": max(waits), "long_jobs_still_running": still.count("running"), "long_jobs": n_workers}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--jobs", type=int, default=200)
    parser.add_argument("--clients", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--engines", default="embedded,rq", help="comma-separated: embedded, rq")
    parser.add_argument("--paces", default="0,0.5", help="comma-separated seconds between a client's requests "
                        "('' : only the short job's wait behind long ones)")
    args = parser.parse_args()
    import psycopg

    base = os.environ.get("PHYSANIM_TEST_POSTGRES_URL", "postgresql+psycopg://postgres@127.0.0.1:5432/test")
    admin = base.replace("postgresql+psycopg://", "postgresql://")
    database = f"physanim_bench_{uuid.uuid4().hex[:8]}"
    redis_port = free_port()
    redis = subprocess.Popen([shutil.which("redis-server") or "redis-server", "--port", str(redis_port), "--bind",
                              "127.0.0.1", "--save", "", "--appendonly", "no"], stdout=subprocess.DEVNULL)
    rows = []
    try:
        with psycopg.connect(admin, autocommit=True) as connection:
            connection.execute(f'CREATE DATABASE "{database}"')
        engines = {
            "embedded": {"PHYSANIM_ENGINE": "embedded", "PHYSANIM_MAX_PARALLEL_JOBS": str(args.workers)},
            "rq": {"PHYSANIM_ENGINE": "rq", "PHYSANIM_REDIS_URL": f"redis://127.0.0.1:{redis_port}/0",
                   "PHYSANIM_DATABASE_URL": base.rsplit("/", 1)[0] + f"/{database}",
                   "PHYSANIM_QUEUE_NAME": "bench"},
        }
        # keys required, each client its own owner, the per-owner limits at their defaults (a client's 10 jobs
        # are within the submission rate's burst and the unfinished-job quota)
        keyed = {"PHYSANIM_REQUIRE_KEYS": "1"}
        waits = []
        for engine, env in engines.items():
            if engine not in args.engines.split(","):
                continue
            env = {**env, **keyed}
            with tempfile.TemporaryDirectory() as directory:
                idle_start = start_start_latency(engine, env, Path(directory)) if args.paces else None
            for pace in map(float, filter(None, args.paces.split(","))):
                with tempfile.TemporaryDirectory() as directory:
                    row = run(engine, env, args.jobs, args.clients, args.workers, Path(directory), pace_s=pace)
                row["idle_start_ms"] = idle_start
                rows.append(row)
            with tempfile.TemporaryDirectory() as directory:
                waits.append(short_behind_long(engine, env, Path(directory), args.workers))
    finally:
        redis.terminate()
        with psycopg.connect(admin, autocommit=True) as connection:
            connection.execute(f'DROP DATABASE IF EXISTS "{database}" WITH (FORCE)')
    print(json.dumps({"benchmark": "jobs", "rows": rows, "short_behind_long": waits}, indent=1))
    print(f"\n{'engine':>9} {'mode':>11} {'ok':>5} {'lost':>5} {'twice':>6} {'enq p50':>8} {'enq p99':>8} "
          f"{'start idle':>11} {'start p50 (queued)':>19} {'jobs/s':>7}")
    for r in rows:
        print(f"{r['engine']:>9} {r['mode']:>11} {r['succeeded']:>5} {r['lost']:>5} {r['ran_twice']:>6} "
              f"{r['enqueue_p50_ms']:6.1f}ms {r['enqueue_p99_ms']:6.1f}ms {r['first_request_max_ms']:6.0f}ms "
              f"{r['idle_start_ms']:9.1f}ms "
              f"{r['start_p50_ms']:17.0f}ms "
              f"{r['throughput_jobs_per_s']:7.1f}")

    print(f"\n{'engine':>9} {'long jobs running':>18} {'short wait p50':>15} {'short wait max':>15}")
    for w in waits:
        running = f"{w['long_jobs_still_running']}/{w['long_jobs']}"
        print(f"{w['engine']:>9} {running:>18} {w['short_wait_p50_ms']:13.0f}ms {w['short_wait_max_ms']:13.0f}ms")


if __name__ == "__main__":
    main()

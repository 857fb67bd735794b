"""`physanim worker`: an RQ worker with casadi and the solvers imported before the first job.

RQ forks a work-horse per job from this preloaded process, so a job starts in milliseconds.
The work-horse claims the job in the store (so no job runs twice), reads its stop flag from
Redis, and records its outcome itself; the worker records a work-horse that died.
"""

import contextlib
import itertools
import logging
import os
import socket
import threading
import time
from collections.abc import Callable
from typing import Any

from redis import Redis
from redis.exceptions import RedisError
from rq import Queue, Worker, get_current_job
from sqlalchemy.exc import SQLAlchemyError

from physanim import tasks
from physanim.jobs.rq_engine import alive_key, queue_names, stop_key
from physanim.jobs.runner import run_job
from physanim.jobs.store import JobStore, utcnow
from physanim.jobs.zygote import JOB_NICENESS
from physanim.lifetime import die_with_parent, kill_group
from physanim.settings import get_settings

log = logging.getLogger("physanim.worker")
STOP_POLL_S = 0.05
PREPARE_MARGIN_S = 5.0  # s more a job's liveness lasts while its worker builds a solver beside it
_store: JobStore | None = None  # made in the worker before it forks, so a work-horse starts connected


def _horse_store() -> JobStore:
    """The worker's store, made safe for this forked work-horse: its dialect is initialized
    already, but pooled connections belong to the parent and must not be shared."""
    global _store
    if _store is None:
        _store = JobStore(get_settings().database_url or "")
    else:
        _store.engine.dispose(close=False)
    return _store


def perform(job_id: str) -> str:
    """Runs in the work-horse (which dies with its worker: a kill -9 of the worker left it running)."""
    die_with_parent()
    os.nice(JOB_NICENESS)
    settings = get_settings()
    store = _horse_store()
    current = get_current_job()
    redis = current.connection if current is not None else Redis.from_url(settings.redis_url)
    worker = os.environ.get("RQ_WORKER_ID", f"{socket.gethostname()}:{os.getpid()}")
    try:
        if not store.claim(job_id, f"rq:{worker}"):
            return "not claimed"  # cancelled while queued, or already taken: never run twice
        # nx: the worker may already have set it for longer (it prepares the next solver meanwhile)
        redis.set(alive_key(job_id), worker, ex=max(1, round(3 * settings.heartbeat_s)), nx=True)
        checked, stop = 0.0, False

        def should_stop() -> bool:  # one Redis round trip at most every STOP_POLL_S
            nonlocal checked, stop
            now = time.monotonic()
            if not stop and now - checked >= STOP_POLL_S:
                checked = now
                try:
                    stop = bool(redis.exists(stop_key(job_id)))
                except RedisError:  # Redis away: nobody can have asked; raising here read as a stop request
                    pass
            return stop

        job = store.get(job_id)
        interactive = job is not None and job.priority == "interactive"
        limit = settings.interactive_timeout_s if interactive else settings.job_timeout_s
        return run_job(store, job_id, should_stop, timeout_s=limit)
    finally:
        store.engine.dispose(close=False)


class PhysanimWorker(Worker):
    """Records in the store a job whose work-horse died or was stopped, and keeps a per-job
    heartbeat from the worker's main process (a solver holding the GIL cannot starve it)."""

    _preparing: threading.Thread | None = None

    def fork_work_horse(self, job: Any, queue: Any) -> None:
        # no fork while the last preparation is half-way: the horse would inherit its half-built caches
        self._finish_preparing()
        super().fork_work_horse(job, queue)
        # After the fork, beside the horse: the next work-horse of this structure inherits the solver. Off the
        # main thread, which watches the horse and beats meanwhile: built there, a cancel or a crash of the
        # horse was seen only once the build (6-30 s) was done, and a lost worker's job lasted a 60 s grace.
        # CasADi takes the GIL in stretches (at most 0.66 s measured in a 45 s build of a 600-step jump), so
        # the job's liveness lasts a few seconds more while a build runs.
        self.connection.set(alive_key(job.id), self.name, ex=self._expiry(preparing=True))
        if _store is not None and job.args:
            record = _store.get(job.args[0])
            if record is not None:
                self._preparing = threading.Thread(target=_prepare, args=(record.spec,), name="prepare", daemon=True)
                self._preparing.start()

    def _finish_preparing(self) -> None:
        if self._preparing is not None:
            self._preparing.join()
            self._preparing = None

    def wait_for_horse(self) -> tuple[int | None, int | None, Any]:
        """RQ waits in one blocking wait4, which its monitoring alarm interrupts by raising: an alarm landing
        as the horse's death is collected loses its exit status (the next wait finds no child, "waitpid
        returned None"), so a killed job could not say which signal killed it. Polling without blocking
        leaves the alarm only sleeps to interrupt."""
        while True:
            try:
                pid, status, rusage = os.wait4(self.horse_pid, os.WNOHANG)
            except ChildProcessError:
                return None, None, None
            if pid:
                return pid, status, rusage
            time.sleep(0.02)

    def maintain_heartbeats(self, job: Any) -> None:
        super().maintain_heartbeats(job)
        preparing = self._preparing is not None and self._preparing.is_alive()
        self.connection.set(alive_key(job.id), self.name, ex=self._expiry(preparing=preparing))

    @staticmethod
    def _expiry(*, preparing: bool) -> int:
        """Seconds a job's liveness key lasts from a beat: three heartbeats, and a margin during a build."""
        return max(1, round(3 * get_settings().heartbeat_s + (PREPARE_MARGIN_S if preparing else 0.0)))

    def handle_job_failure(self, job: Any, queue: Any, started_job_registry: Any = None, exc_string: str = "") -> None:
        super().handle_job_failure(job, queue, started_job_registry=started_job_registry, exc_string=exc_string)
        store = JobStore(get_settings().database_url or "")
        try:
            record = store.get(job.id)
            if record is None or record.status != "running":
                return
            reason = exc_string.strip().splitlines()[-1] if exc_string.strip() else "unknown"
            timeout = get_settings().job_timeout_s
            elapsed = (utcnow() - record.started_at).total_seconds() if record.started_at else 0.0
            if record.cancel_requested:
                store.finish(job.id, "cancelled", error={
                    "code": "cancelled", "details": None,
                    "message": "cancelled; the job's work-horse was stopped after the grace period"})
            elif elapsed > timeout:
                store.fail_running(job.id, "timeout", f"the job ran past its time limit of {timeout:g} s and its "
                                   f"work-horse was stopped ({reason})")
            else:
                store.fail_running(job.id, "process_died", f"the job's work-horse died: {reason}")
        finally:
            store.close()


def _prepare(spec: dict[str, Any]) -> None:
    try:
        tasks.prepare(tasks.parse_spec(spec))
    except Exception:  # the job meets the same problem itself and reports it
        log.debug("prepare failed; the job builds what it needs", exc_info=True)


def _wait_for(what: str, ready: Callable[[], object], errors: tuple[type[BaseException], ...]) -> None:
    """Call ready() until it stops raising one of `errors`, saying so once and then every minute or so, with a
    growing pause (0.5 s to 10 s): a worker started before its store, its schema or Redis waits, it does not
    exit with a traceback."""
    pause, said = 0.5, -1e9
    while True:
        try:
            ready()
            if said > -1e9:
                log.warning("physanim worker: ready: %s", what)
            return
        except errors as error:
            if time.monotonic() - said > 60:
                said = time.monotonic()
                log.warning("physanim worker: waiting for %s (%s: %s)", what, type(error).__name__,
                            str(error).strip().splitlines()[0][:200] if str(error).strip() else "")
            time.sleep(pause)
            pause = min(10.0, pause * 2)


def _end_horse(worker: Worker) -> None:
    """The work-horse of a worker that lost Redis: ended with it (its job is worker_lost by then, or soon), so no
    process of a job outlives the worker that ran it."""
    pid = getattr(worker, "horse_pid", 0) or 0
    if pid <= 0:
        return
    kill_group(pid)  # RQ makes each work-horse a process group: the compiler it may run goes with it
    with contextlib.suppress(ChildProcessError):
        os.waitpid(pid, 0)


def run_worker(*, burst: bool = False, name: str | None = None, interactive_only: bool = False) -> None:
    import casadi  # noqa: F401  (preloaded: every forked work-horse has it)

    import physanim.tasks  # noqa: F401

    global _store
    settings = get_settings()
    _store = JobStore(settings.database_url or "")
    # connect once: SQLAlchemy initializes the dialect on the first connection; a store without its schema
    # yet (the API migrates it at start-up) is waited for like a store that does not answer
    _wait_for("the job store and its schema", lambda: _store.page(limit=1), (SQLAlchemyError,))
    _store.engine.dispose()
    base = name or f"physanim-{socket.gethostname()}-{os.getpid()}"
    for generation in itertools.count():
        redis = Redis.from_url(settings.redis_url)
        _wait_for("Redis (the job queue)", redis.ping, (RedisError,))
        # after a reconnect, a new name: a Redis that kept the old registration would refuse the same one
        # interactive jobs first (RQ takes from its queues in order); an interactive-only worker keeps a slot
        # free for them whatever the batch queue holds
        names = queue_names(settings.queue_name)[:1 if interactive_only else 2]
        worker = PhysanimWorker([Queue(n, connection=redis) for n in names], connection=redis,
                                name=base if generation == 0 else f"{base}-{generation}",
                                job_monitoring_interval=max(1, round(settings.heartbeat_s)))
        try:
            worker.work(burst=burst, with_scheduler=False, logging_level="WARNING")
            return
        except RedisError as error:
            # Redis went away (restarted, or the network): the job running now, if any, loses its heartbeat and
            # the API ends it as worker_lost; this worker comes back for the next ones
            log.warning("physanim worker: lost Redis (%s); reconnecting", type(error).__name__)
            _end_horse(worker)
            with contextlib.suppress(Exception):
                redis.close()
            time.sleep(1.0)


def worker_alive() -> bool:
    """Whether a physanim worker on this host is registered on the queue and heartbeating (a container's
    health check: a worker that exited, or hangs without heartbeats, is unhealthy even when Redis answers)."""
    settings = get_settings()
    redis = Redis.from_url(settings.redis_url)
    try:
        workers = [w for n in queue_names(settings.queue_name) for w in Worker.all(connection=redis,
                                                                                    queue=Queue(n, connection=redis))]
    except RedisError:
        return False
    finally:
        redis.close()
    fresh = 3 * max(1.0, settings.heartbeat_s) + 5.0  # RQ beats every job_monitoring_interval, idle or not
    here = socket.gethostname()
    return any(w.hostname == here and w.last_heartbeat is not None  # RQ's times are aware, in UTC
               and (utcnow() - w.last_heartbeat).total_seconds() < fresh for w in workers)

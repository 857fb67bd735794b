"""The rq engine: jobs queued in Redis (RQ), run by `physanim worker` processes on any machine,
kept with their progress and results in the job store (PostgreSQL when deployed).

The store is the truth; RQ only carries work. A monitor thread in the API reconciles the two:
it ends jobs whose work-horse or worker died (RQ moves them to its failed registry, or their
heartbeat expires), sends RQ's stop-job command to a job that outlived its cancel grace period,
and re-enqueues queued jobs that Redis lost (Redis here keeps nothing on disk).

Two queues carry the two priority classes (jobs/scheduling.py): interactive jobs go to
`<queue_name>-interactive`, which every worker takes from first (RQ dequeues in the order of its
queues), and which workers started with `--interactive-only` take from alone, so a deployment that
runs one such worker starts a short job at once while the others run long ones. Fairness between
owners within a queue is the embedded engine's only: RQ's queues are first in, first out.
"""

import contextlib
import logging
import threading
import time
from datetime import timedelta

from redis import Redis
from redis.exceptions import RedisError
from rq import Queue
from rq.command import send_stop_job_command
from rq.exceptions import InvalidJobOperation, NoSuchJobError
from rq.job import Job as RQJob
from rq.job import JobStatus
from rq.registry import StartedJobRegistry
from rq.worker import Worker

from physanim.jobs.store import Job, JobStore, utcnow
from physanim.settings import Settings

log = logging.getLogger(__name__)
PERFORM = "physanim.jobs.rq_worker.perform"
RECONCILE_S = 1.0
LOST_AFTER_S = 5.0
LOST_AFTER = timedelta(seconds=LOST_AFTER_S)


def stop_key(job_id: str) -> str:
    return f"physanim:stop:{job_id}"


def queue_names(queue_name: str) -> tuple[str, str]:
    """(interactive, batch): the queues of the two priority classes, in the order workers take from them."""
    return f"{queue_name}-interactive", queue_name


def alive_key(job_id: str) -> str:
    """Set by the worker running the job; expires 3 heartbeats after the worker falls silent."""
    return f"physanim:alive:{job_id}"


class RQEngine:
    name = "rq"

    def __init__(self, store: JobStore, settings: Settings):
        self.store = store
        self.settings = settings
        self.redis = Redis.from_url(settings.redis_url)
        self.queue = Queue(settings.queue_name, connection=self.redis)
        self.interactive_queue = Queue(queue_names(settings.queue_name)[0], connection=self.redis)
        self._hard_stop_at: dict[str, float] = {}
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self._thread: threading.Thread | None = None
        self._lost_checked = 0.0  # monotonic time of the last look for queued jobs Redis lost

    def start(self) -> None:
        self._thread = threading.Thread(target=self._loop, name="physanim-rq-monitor", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stopping.set()
        if self._thread is not None:
            self._thread.join(timeout=10)
        self.redis.close()

    def submit(self, job_id: str) -> None:
        # RQ's own timeout is the hard limit; the runner stops the solver cooperatively before it.
        job = self.store.get(job_id)
        interactive = job is not None and job.priority == "interactive"
        limit = self.settings.interactive_timeout_s if interactive else self.settings.job_timeout_s
        hard_timeout = max(1, round(limit + self.settings.cancel_grace_s + 2))
        try:
            (self.interactive_queue if interactive else self.queue).enqueue(
                PERFORM, job_id, job_id=job_id, job_timeout=hard_timeout, result_ttl=600, failure_ttl=7 * 86400)
        except RedisError:  # the job is in the store; the monitor queues it again when Redis is back
            log.exception("could not enqueue job %s", job_id)

    def cancel(self, job_id: str) -> bool:
        if self.store.cancel_queued(job_id):
            # Redis away: the store says cancelled, and a worker that takes the job later cannot claim it
            with contextlib.suppress(NoSuchJobError, InvalidJobOperation, RedisError):
                RQJob.fetch(job_id, connection=self.redis).cancel()
            return True
        if not self.store.request_cancel(job_id):
            return False
        self.redis.set(stop_key(job_id), 1, ex=86400)
        job = self.store.get(job_id)
        # nothing reported yet: still building its solver, where the stop flag is not read (see embedded.py)
        grace = self.settings.cancel_grace_s if job is not None and job.progress is not None else 0.0
        with self._lock:
            self._hard_stop_at[job_id] = time.monotonic() + grace
        return True

    def running_count(self) -> int:
        return self.store.count_with_status("running")

    def workers(self) -> tuple[int | None, str | None]:
        """Live RQ workers on either queue, or (None, why) when Redis does not answer."""
        try:
            names = {w.name for q in (self.queue, self.interactive_queue)
                     for w in Worker.all(connection=self.redis, queue=q)}
            return len(names), None
        except RedisError as error:
            return None, f"Redis (the job queue) is unavailable: {type(error).__name__}"

    # -- the monitor
    def _loop(self) -> None:
        while not self._stopping.wait(RECONCILE_S):
            try:
                self.reconcile()
            except Exception:  # Redis or the store may blink; the monitor must not die of it
                log.exception("rq reconcile failed")

    def reconcile(self) -> None:
        now = time.monotonic()
        with self._lock:
            due = [job_id for job_id, at in self._hard_stop_at.items() if at <= now]
            for job_id in due:
                del self._hard_stop_at[job_id]
        for job_id in due:
            job = self.store.get(job_id)
            if job is not None and job.status == "running":
                with contextlib.suppress(NoSuchJobError, InvalidJobOperation):
                    send_stop_job_command(self.redis, job_id)
        # Jobs whose worker died: their heartbeat expires and RQ moves them to the failed registry.
        StartedJobRegistry(queue=self.queue).cleanup()
        StartedJobRegistry(queue=self.interactive_queue).cleanup()
        # One query and one Redis round trip for all running jobs, whatever their number: this thread
        # shares the API's interpreter, and a loop of per-job calls here delays every request.
        running = [j for j in self.store.with_status("running", limit=10_000) if (j.worker or "").startswith("rq:")]
        for job, alive in zip(running, self._exist([alive_key(j.id) for j in running]), strict=True):
            self._reconcile_running(job, alive)
        if now - self._lost_checked >= LOST_AFTER_S:  # queued jobs Redis lost: looked for now and then
            self._lost_checked = now
            old = self.store.with_status("queued", limit=10_000, created_before=utcnow() - LOST_AFTER)
            for job, known in zip(old, self._exist([RQJob.key_for(j.id) for j in old]), strict=True):
                if not known and (now_job := self.store.get(job.id)) is not None and now_job.status == "queued":
                    log.warning("job %s was lost by Redis; queueing it again", job.id)
                    self.submit(job.id)

    def _exist(self, keys: list) -> list[bool]:
        """Whether each Redis key exists, in one round trip."""
        if not keys:
            return []
        with self.redis.pipeline(transaction=False) as pipe:
            for key in keys:
                pipe.exists(key)
            return [bool(n) for n in pipe.execute()]

    def _reconcile_running(self, job: Job, alive: bool) -> None:
        job_id = job.id
        if not alive:
            self.store.fail_running(job_id, "worker_lost", "the worker running this job stopped sending heartbeats "
                                    f"(none for {3 * self.settings.heartbeat_s:g} s); it is presumed dead")
            with contextlib.suppress(NoSuchJobError, InvalidJobOperation):
                RQJob.fetch(job_id, connection=self.redis).cancel()
            return
        try:
            rq_job = RQJob.fetch(job_id, connection=self.redis)
            status = rq_job.get_status()
        except NoSuchJobError:
            self.store.fail_running(job_id, "lost", "the queue no longer knows this job (Redis lost it)")
            return
        if status not in (JobStatus.FAILED, JobStatus.STOPPED, JobStatus.CANCELED):
            return
        if job.cancel_requested:
            self.store.finish(job_id, "cancelled", error={
                "code": "cancelled", "details": None,
                "message": "cancelled; the job's work-horse was stopped after the grace period"})
            return
        reason = _failure_reason(rq_job)
        self.store.fail_running(job_id, "process_died", f"the job's worker process failed: {reason}")


def _failure_reason(rq_job: RQJob) -> str:
    with contextlib.suppress(Exception):
        result = rq_job.latest_result()
        if result is not None and result.exc_string:
            return result.exc_string.strip().splitlines()[-1]
    return "no reason recorded (its worker stopped sending heartbeats)"

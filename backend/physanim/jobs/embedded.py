"""The embedded engine: no servers, one process per job, at most `max_parallel_jobs` at once.

A dispatcher thread in the server claims queued jobs and starts each in its own process, from a
forkserver that has casadi and the tasks imported already (a job starts in milliseconds, and no
solver ever runs in the server's event loop). Cancelling sets the job's stop flag, which the
solver's iteration callback reads; a job still alive after the grace period is killed.
"""

import logging
import multiprocessing as mp
import os
import socket
import threading
import time
from dataclasses import dataclass
from typing import Any

from physanim.jobs.runner import run_job_process
from physanim.jobs.store import JobStore
from physanim.settings import Settings

log = logging.getLogger(__name__)


@dataclass
class _Running:
    process: Any
    stop: Any
    started: float = 0.0
    kill_at: float | None = None


class EmbeddedEngine:
    name = "embedded"

    def __init__(self, store: JobStore, settings: Settings):
        self.store = store
        self.settings = settings
        self.worker_id = f"embedded:{socket.gethostname()}:{os.getpid()}"
        self._ctx = mp.get_context("forkserver")
        self._ctx.set_forkserver_preload(["casadi", "physanim.tasks", "physanim.jobs.runner"])
        self._running: dict[str, _Running] = {}
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._stopping = threading.Event()
        self._thread: threading.Thread | None = None

    # -- life cycle
    def start(self) -> None:
        self._recover()
        self._thread = threading.Thread(target=self._loop, name="physanim-dispatcher", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop dispatching; jobs still running are stopped and go back to the queue."""
        self._stopping.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout=10)
        with self._lock:
            running = list(self._running.items())
            self._running.clear()
        for job_id, run in running:
            run.stop.set()
            run.process.kill()
            run.process.join(timeout=5)
            self.store.requeue(job_id)

    def _recover(self) -> None:
        """Jobs left running by a server that died cannot be resumed: say so."""
        for job_id in self.store.ids_with_status("running", limit=10_000):
            job = self.store.get(job_id)
            if job is not None and (job.worker or "").startswith("embedded:"):
                self.store.fail_running(job_id, "interrupted", "the server stopped while this job was running")

    # -- requests from the API
    def submit(self, job_id: str) -> None:
        self._wake.set()

    def cancel(self, job_id: str) -> bool:
        """Cancel a queued job at once, or ask a running one to stop. False if neither applies."""
        if self.store.cancel_queued(job_id):
            return True
        if not self.store.request_cancel(job_id):
            return False
        with self._lock:
            run = self._running.get(job_id)
            if run is not None:
                run.stop.set()
                run.kill_at = time.monotonic() + self.settings.cancel_grace_s
        self._wake.set()
        return True

    # -- the dispatcher
    def _loop(self) -> None:
        while not self._stopping.is_set():
            try:
                self._reap()
                self._start_queued()
            except Exception:  # the dispatcher must outlive any one bad job or store hiccup
                log.exception("dispatcher iteration failed")
            self._wake.wait(timeout=0.1)
            self._wake.clear()

    def _start_queued(self) -> None:
        with self._lock:
            free = self.settings.max_parallel_jobs - len(self._running)
        if free <= 0 or self._stopping.is_set():
            return
        for job_id in self.store.ids_with_status("queued", limit=free):
            stop = self._ctx.Event()
            process = self._ctx.Process(target=run_job_process,
                                        args=(job_id, self.store.url, stop, self.settings.job_timeout_s),
                                        name=f"physanim-job-{job_id[:8]}", daemon=True)
            # Claim and register under the lock: a cancel that sees the job running finds its flag.
            with self._lock:
                if not self.store.claim(job_id, self.worker_id):
                    continue
                self._running[job_id] = _Running(process=process, stop=stop, started=time.monotonic())
            process.start()

    def _reap(self) -> None:
        now = time.monotonic()
        with self._lock:
            items = list(self._running.items())
        for job_id, run in items:
            if run.process.is_alive():
                overdue = now - run.started > self.settings.job_timeout_s + self.settings.cancel_grace_s
                if (run.kill_at is not None and now >= run.kill_at) or overdue:
                    run.process.kill()
                continue
            run.process.join()
            with self._lock:
                self._running.pop(job_id, None)
            job = self.store.get(job_id)
            if job is None or job.status != "running":
                continue  # the job recorded its own outcome
            code = run.process.exitcode
            if job.cancel_requested:
                self.store.finish(job_id, "cancelled", error={
                    "code": "cancelled", "message": "cancelled; the job's process was stopped after the grace period",
                    "details": None})
            elif now - run.started > self.settings.job_timeout_s:
                self.store.fail_running(job_id, "timeout", f"the job ran past its time limit of "
                                        f"{self.settings.job_timeout_s:g} s and its process was killed")
            else:
                how = f"was killed by signal {-code}" if code is not None and code < 0 else f"exited with code {code}"
                self.store.fail_running(job_id, "process_died", f"the job's process {how} before it finished")

    def running_count(self) -> int:
        with self._lock:
            return len(self._running)

"""The embedded engine: no servers, one process per job, at most `max_parallel_jobs` at once, and beside
them `interactive_slots` that only interactive jobs take (jobs/scheduling.py picks which job starts next:
interactive first, the owners taking turns).

A dispatcher thread in the server claims queued jobs and asks the zygote (jobs/zygote.py) to
fork a process for each, from a process that has casadi and the tasks imported and the job's
solver built already: a job starts in milliseconds, no solver ever runs in the server's event
loop, and a re-solve of the same structure does not build again. Cancelling sends the job's
process SIGUSR1, which sets the stop flag its solver reads every iteration; a job still alive
after the grace period is killed.
"""

import logging
import multiprocessing as mp
import os
import signal
import socket
import threading
import time
from dataclasses import dataclass
from typing import Any

from physanim.jobs.scheduling import Priority, Running, next_starts, note_start, timeout_words
from physanim.jobs.store import JobStore
from physanim.jobs.zygote import zygote_main
from physanim.lifetime import kill_group
from physanim.settings import Settings

log = logging.getLogger(__name__)
QUEUE_READ_S = 1.0  # the queue read this often at least (a job queued by another process of the same store)
PRELOAD = ["casadi", "numpy", "scipy.sparse.linalg", "physanim.tasks", "physanim.jobs.runner"]


@dataclass
class _Running:
    started: float
    owner: str | None = None
    priority: Priority = "batch"
    reserved: bool = False  # it holds one of the slots only interactive jobs take
    pid: int | None = None
    stop_sent: bool = False
    kill_at: float | None = None
    killed: bool = False  # SIGKILL sent; its exit may be reported much later (the zygote is preparing)


class EmbeddedEngine:
    name = "embedded"

    def __init__(self, store: JobStore, settings: Settings):
        self.store = store
        self.settings = settings
        self.worker_id = f"embedded:{socket.gethostname()}:{os.getpid()}"
        self._ctx = mp.get_context("spawn")
        self._zygote: Any = None
        self._conn: Any = None
        self._running: dict[str, _Running] = {}
        self._last_start: dict[str | None, int] = {}  # owner -> the number of its last start (the owners' turns)
        # the queue is read when something changed (a submit, a job's end, a cancel), else once a second: with a
        # batch job in the general slot the reserved one stays free, and the loop wakes every 20 ms
        self._queue_changed = True
        self._queue_read_at = 0.0
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._stopping = threading.Event()
        self._thread: threading.Thread | None = None

    # -- life cycle
    def start(self) -> None:
        self._recover()
        self._start_zygote()
        self._thread = threading.Thread(target=self._loop, name="physanim-dispatcher", daemon=True)
        self._thread.start()

    def _start_zygote(self) -> None:
        self._conn, child = self._ctx.Pipe()
        self._zygote = self._ctx.Process(target=zygote_main, args=(child, PRELOAD, os.getpid()),
                                         name="physanim-zygote", daemon=True)
        self._zygote.start()
        child.close()

    def stop(self) -> None:
        """Stop dispatching; jobs still running are stopped and go back to the queue."""
        self._stopping.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout=10)
        for job_id in self._kill_all():
            self.store.requeue(job_id)
        try:
            self._conn.send(("quit",))
        except OSError:
            pass
        self._zygote.join(timeout=5)
        if self._zygote.is_alive():
            self._zygote.kill()

    def _recover(self) -> None:
        """Jobs left running by a server that died cannot be resumed: say so."""
        for job_id in self.store.ids_with_status("running", limit=10_000):
            job = self.store.get(job_id)
            if job is not None and (job.worker or "").startswith("embedded:"):
                self.store.fail_running(job_id, "interrupted", "the server stopped while this job was running")

    # -- requests from the API
    def submit(self, job_id: str) -> None:
        self._queue_changed = True
        self._wake.set()

    def cancel(self, job_id: str) -> bool:
        """Cancel a queued job at once, or ask a running one to stop. False if neither applies."""
        if self.store.cancel_queued(job_id):
            return True
        if not self.store.request_cancel(job_id):
            return False
        job = self.store.get(job_id)
        # A job that has reported nothing yet is still building its solver, where no stop flag is read:
        # waiting the grace period for it only delays the cancel (2.2-3.7 s); it has no iterate to keep.
        grace = self.settings.cancel_grace_s if job is not None and job.progress is not None else 0.0
        with self._lock:
            run = self._running.get(job_id)
            if run is not None:
                run.kill_at = time.monotonic() + grace
                if run.pid is not None:
                    run.stop_sent = self._signal(run.pid, signal.SIGUSR1)
        self._wake.set()
        return True

    def running_count(self) -> int:
        with self._lock:
            return len(self._running)

    def workers(self) -> tuple[int | None, str | None]:
        """The job slots of this server (its own processes run the jobs), or why there are none."""
        alive = self._thread is not None and self._thread.is_alive()
        slots = self.settings.max_parallel_jobs + self.settings.interactive_slots
        return (slots, None) if alive else (0, "the job dispatcher is not running")

    # -- the dispatcher
    def _loop(self) -> None:
        while not self._stopping.is_set():
            try:
                self._receive()
                self._enforce_limits()
                self._start_queued()
            except Exception:  # the dispatcher must outlive any one bad job or store hiccup
                log.exception("dispatcher iteration failed")
            self._wake.wait(timeout=0.02 if self._running else 0.2)
            self._wake.clear()

    def _timeout(self, run: _Running) -> float:
        return self.settings.interactive_timeout_s if run.priority == "interactive" else self.settings.job_timeout_s

    def _start_queued(self) -> None:
        if not self._zygote.is_alive():
            self._zygote_died()
        general, reserved = self.settings.max_parallel_jobs, self.settings.interactive_slots
        with self._lock:
            running = [Running(r.owner, r.priority, r.reserved) for r in self._running.values()]
        if len(running) >= general + reserved or self._stopping.is_set():
            return
        now = time.monotonic()
        if not self._queue_changed and now - self._queue_read_at < QUEUE_READ_S:
            return
        self._queue_changed, self._queue_read_at = False, now
        queued = {q.id: q for q in self.store.queue()}
        for start in next_starts(list(queued.values()), running, general=general, reserved=reserved,
                                 last_start=self._last_start):
            q = queued[start.id]
            run = _Running(started=time.monotonic(), owner=q.owner, priority=q.priority, reserved=start.reserved)
            # Claim and register under the lock: a cancel that sees the job running finds it here.
            with self._lock:
                if not self.store.claim(start.id, self.worker_id):
                    continue
                self._running[start.id] = run
            note_start(self._last_start, q.owner)
            job = self.store.get(start.id)
            self._conn.send(("run", start.id, job.spec, self.store.url, self._timeout(run)))

    def _receive(self) -> None:
        while self._conn.poll():
            try:
                message = self._conn.recv()
            except (EOFError, OSError):
                return
            kind, job_id, value = message
            with self._lock:
                run = self._running.get(job_id)
            if run is None:
                continue
            if kind == "started":
                with self._lock:
                    run.pid = value
                    if run.kill_at is not None and not run.stop_sent:  # cancelled before it had a pid
                        run.stop_sent = self._signal(value, signal.SIGUSR1)
            elif kind == "exit":
                with self._lock:
                    self._running.pop(job_id, None)
                self._queue_changed = True  # a slot came free
                self._ended(job_id, value, run)

    def _enforce_limits(self) -> None:
        now = time.monotonic()
        with self._lock:
            runs = list(self._running.items())
        for job_id, run in runs:
            overdue = now - run.started > self._timeout(run) + self.settings.cancel_grace_s
            cancelled = run.kill_at is not None and now >= run.kill_at
            if run.pid is None or run.killed or not (cancelled or overdue):
                continue
            run.killed = self._signal(run.pid, signal.SIGKILL)
            if run.killed and cancelled and not overdue:
                # said now: the zygote reports the exit only once it has prepared the next structure, which
                # may take as long as the build the cancel interrupted
                self.store.finish(job_id, "cancelled", error={
                    "code": "cancelled", "details": None,
                    "message": "cancelled; the job's process was stopped (after the grace period, if it was "
                               "iterating)"})

    def _ended(self, job_id: str, code: int, run: _Running) -> None:
        job = self.store.get(job_id)
        if job is None or job.status != "running":
            return  # the job recorded its own outcome
        if job.cancel_requested:
            self.store.finish(job_id, "cancelled", error={
                "code": "cancelled", "details": None,
                "message": "cancelled; the job's process was stopped (after the grace period, if it was iterating)"})
        elif time.monotonic() - run.started > self._timeout(run):
            self.store.fail_running(job_id, "timeout", f"{timeout_words(run.priority, self._timeout(run))}; its "
                                    "process was killed")
        else:
            how = f"was killed by signal {-code}" if code < 0 else f"exited with code {code}"
            self.store.fail_running(job_id, "process_died", f"the job's process {how} before it finished")

    def _zygote_died(self) -> None:
        """Its job processes die with their pipe; fail them with the reason and start a new zygote."""
        log.error("the zygote process died (exit code %s); starting a new one", self._zygote.exitcode)
        for job_id in self._kill_all():
            self.store.fail_running(job_id, "process_died", "the process that starts jobs died while this job ran")
        self._start_zygote()

    def _kill_all(self) -> list[str]:
        """Kill every running job's process and forget them; returns their ids."""
        with self._lock:
            running = list(self._running.items())
            self._running.clear()
        self._queue_changed = True
        for _, run in running:
            if run.pid is not None:
                self._signal(run.pid, signal.SIGKILL)
        return [job_id for job_id, _ in running]

    @staticmethod
    def _signal(pid: int, signum: int) -> bool:
        if signum == signal.SIGKILL:  # the job and what it runs (a compiler); a stop request is for the job alone
            return kill_group(pid)
        try:
            os.kill(pid, signum)
            return True
        except ProcessLookupError:
            return False


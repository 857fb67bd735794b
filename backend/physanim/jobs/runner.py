"""What runs a job, in whatever process an engine gives it: load the spec, solve, store the outcome.

Every engine calls `run_job` with a `should_stop`; it talks only to the store.
"""

import logging
import os
import re
import time
from typing import Any

from pydantic import BaseModel

from physanim import tasks
from physanim.jobs.outcome import job_outcome
from physanim.jobs.reporting import ProgressWriter
from physanim.jobs.scheduling import timeout_words
from physanim.jobs.store import JobStore
from physanim.progress import StopFn

log = logging.getLogger(__name__)
PATH = re.compile(r"(?:[A-Za-z]:)?(?:[/\\][^/\\\s:'\"()]+)+[/\\]([^/\\\s:'\"()]+)")


def run_job(store: JobStore, job_id: str, should_stop: StopFn, *, timeout_s: float | None = None) -> str:
    """Solve a claimed (running) job and record its final status; returns that status.

    Past `timeout_s` the solver is asked to stop, and the job fails as timed out.
    """
    job = store.get(job_id)
    if job is None:
        return "missing"
    store.set_pid(job_id, os.getpid())
    deadline = None if timeout_s is None else time.monotonic() + timeout_s

    def timed_out() -> bool:
        return deadline is not None and time.monotonic() > deadline

    writer = ProgressWriter(store, job_id)
    try:
        spec = tasks.parse_spec(job.spec)
        solved = tasks.solve(spec, report=writer.report, should_stop=lambda: should_stop() or timed_out(),
                             warm_start=warm_start_state(store, spec))
    except Exception as err:  # a crash is a result too: the job says why, the server goes on
        writer.close()
        if timed_out():  # e.g. RQ's own time limit, raised in the middle of a solver build
            store.fail_running(job_id, "timeout", f"{timeout_words(job.priority, timeout_s)} ({err})")
        else:
            log.exception("job %s failed", job_id)  # the traceback, for operators
            store.fail_running(job_id, "exception", public_reason(err, job_id))
        return "failed"
    writer.close()  # every progress event before the status event
    motion = solved.motion
    status, error = job_outcome(motion)
    if status not in ("succeeded", "infeasible") and timed_out() and not should_stop():
        # Past the deadline the solver was told to stop, and it ends however it can: IPOPT says
        # User_Requested_Stop, or reports an error when RQ's hard time limit fired inside a callback.
        ended = motion.solver.return_status
        status, error = "failed", {"code": "timeout", "details": {"return_status": ended},
                                   "message": f"{timeout_words(job.priority, timeout_s)} (the solver ended "
                                              f"with {ended})"}
    warm = None if solved.warm_start is None else solved.warm_start.model_dump_json()
    store.finish(job_id, status, error=error, motion_json=motion.model_dump_json(), warm_start_json=warm)
    return status


def public_reason(err: BaseException, job_id: str) -> str:
    """What a client is told of a crash: the exception's kind and words, with file paths cut to their file
    names (a CasADi error names its C++ source by absolute path); the traceback goes to the server's log."""
    words = PATH.sub(r"\1", str(err)).strip()
    return f"{type(err).__name__}: {words} (the traceback is in the server's log under job {job_id})"


def warm_start_state(store: JobStore, spec: Any) -> BaseModel | None:
    """The warm-start state the job a spec names in `warm_start` left, typed by the spec's kind; None when that
    job left none (it is unknown, unfinished, of another kind): the solve then starts cold."""
    job_id = getattr(spec, "warm_start", None)
    found = store.warm_start_json(job_id) if job_id else None
    return None if found is None else tasks.warm_start_of(spec, *found)


def run_job_process(job_id: str, database_url: str, stop_event, timeout_s: float | None = None) -> None:  # noqa: ANN001
    """Entry point of a job process started by the embedded engine (stop_event: a multiprocessing Event)."""
    store = JobStore(database_url)
    try:
        run_job(store, job_id, stop_event.is_set, timeout_s=timeout_s)
    finally:
        store.close()

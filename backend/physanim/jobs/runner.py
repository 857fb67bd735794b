"""What runs inside a job's own process: load the spec, solve, store the outcome.

Any engine calls `run_job`; it is given a `should_stop` and talks only to the store.
"""

import traceback

from physanim import tasks
from physanim.jobs.outcome import job_outcome
from physanim.jobs.store import JobStore
from physanim.progress import Progress, StopFn


def run_job(store: JobStore, job_id: str, should_stop: StopFn) -> str:
    """Solve a claimed (running) job and record its final status; returns that status."""
    job = store.get(job_id)
    if job is None:
        return "missing"
    try:
        spec = tasks.parse_spec(job.spec)

        def report(progress: Progress) -> None:
            store.add_progress(job_id, progress.as_dict())

        motion = tasks.solve(spec, report=report, should_stop=should_stop)
    except Exception as err:  # a crash is a result too: the job says why, the server goes on
        store.fail_running(job_id, "exception", f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=8)}")
        return "failed"
    status, error = job_outcome(motion)
    store.finish(job_id, status, error=error, motion_json=motion.model_dump_json())
    return status


def run_job_process(job_id: str, database_url: str, stop_event) -> None:  # noqa: ANN001 (a multiprocessing Event)
    """Entry point of a job process started by the embedded engine."""
    store = JobStore(database_url)
    try:
        run_job(store, job_id, stop_event.is_set)
    finally:
        store.close()

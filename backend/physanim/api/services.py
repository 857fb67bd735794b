"""What the routes call: submitting, reading, cancelling jobs. No HTTP here, only domain errors."""

import json
from typing import Any, Protocol

from pydantic import ValidationError
from sqlalchemy.exc import SQLAlchemyError

from physanim import __version__, tasks
from physanim.api.auth import OPEN, Principal
from physanim.api.errors import Conflict, InvalidField, NotFound
from physanim.api.schemas import HealthPublic
from physanim.jobs.scheduling import Priority
from physanim.jobs.store import Job, JobStore, is_job_id, utcnow
from physanim.models.schema import Model
from physanim.motion import Motion
from physanim.motion.export import FORMATS, Format, NotExportable


class Engine(Protocol):
    name: str

    def submit(self, job_id: str) -> None: ...
    def cancel(self, job_id: str) -> bool: ...
    def running_count(self) -> int: ...
    def workers(self) -> tuple[int | None, str | None]: ...


STALLED_S = 30.0  # a queued job waiting this long with no worker alive is a problem to report


def health(store: JobStore, engine: Engine) -> HealthPublic:
    """What the jobs need, checked now: the store answers, the engine has workers; what waits and for how long."""
    problems: list[str] = []
    queued = oldest_s = running = None
    try:
        queued, oldest = store.queue_summary()
        running = store.count_with_status("running")
        oldest_s = None if oldest is None else max(0.0, (utcnow() - oldest).total_seconds())
    except SQLAlchemyError as error:
        problems.append(f"the job store is unavailable ({type(error).__name__}): nothing can be submitted or read")
    workers, trouble = engine.workers()
    if trouble:
        problems.append(trouble)
    elif workers == 0 and queued:
        problems.append(f"no worker is running: {queued} queued jobs wait" + (
            f" (the oldest for {oldest_s:.0f} s)" if oldest_s is not None else ""))
    return HealthPublic(status="degraded" if problems else "ok", version=__version__, engine=engine.name,
                        running_jobs=running, queued_jobs=queued, oldest_queued_s=oldest_s, workers=workers,
                        problems=problems)


def submit_job(store: JobStore, engine: Engine, spec: Any, who: Principal = OPEN,
               priority: Priority | None = None) -> Job:
    """Store and queue a job of `who`; what its spec names by job id (only `who`'s own jobs) is copied in
    first (the job keeps it). Its priority class is the client's, else the one its kind gives the spec."""

    def lookup(job_id: str) -> tasks.Reference | None:
        job, text = store.get(job_id), store.result_json(job_id)
        if job is None or text is None or not who.may_see(job):
            return None
        return tasks.Reference(job.kind, json.loads(text))

    warm = getattr(spec, "warm_start", None)
    if isinstance(warm, str) and not is_job_id(warm):
        raise InvalidField(("warm_start",), f"{warm[:40]!r} is not a job id (32 hexadecimal digits, as POST "
                                            "/api/jobs answers)")
    try:
        spec = tasks.resolve(spec, lookup)
    except tasks.SpecReferenceError as error:
        raise InvalidField(error.loc, str(error)) from None
    except ValidationError as error:  # the copied data fails the spec's own checks
        first = error.errors()[0]
        raise InvalidField(tuple(first["loc"]), first["msg"]) from None
    job = store.create(spec.kind, spec.model_dump(mode="json"), owner=who.owner,
                       priority=priority or tasks.default_priority(spec))
    engine.submit(job.id)
    return job


def get_job(store: JobStore, job_id: str, who: Principal = OPEN) -> Job:
    """The job, if `who` may see it: another owner's job is, to them, no job at all."""
    job = store.get(job_id)
    if job is None or not who.may_see(job):
        raise NotFound(f"no job with id {job_id!r}")
    return job


def cancel_job(store: JobStore, engine: Engine, job_id: str, who: Principal = OPEN) -> Job:
    job = get_job(store, job_id, who)
    if job.finished:
        raise Conflict(f"job {job_id} has already finished ({job.status}); there is nothing to cancel")
    engine.cancel(job_id)
    return get_job(store, job_id, who)


def job_result(store: JobStore, job_id: str, who: Principal = OPEN) -> str:
    """The Motion of a finished job, as stored JSON text."""
    job = get_job(store, job_id, who)
    if not job.finished:
        raise Conflict(f"job {job_id} is {job.status}; its result exists once it has finished")
    motion = store.result_json(job_id)
    if motion is None:
        reason = job.error["message"] if job.error else job.status
        raise NotFound(f"job {job_id} finished as {job.status} without a result: {reason}")
    return motion


def job_model(store: JobStore, job_id: str, who: Principal = OPEN) -> Model | None:
    """The articulated model of a job's stored spec (tasks.model_of); None without one, or for a spec that no
    longer parses."""
    try:
        return tasks.model_of(tasks.parse_spec(get_job(store, job_id, who).spec))
    except ValidationError:
        return None


def export_result(store: JobStore, job_id: str, name: str, who: Principal = OPEN) -> tuple[bytes, Format]:
    """A finished job's Motion written in the export format `name` (motion/export)."""
    form = FORMATS[name]
    motion = Motion.model_validate_json(job_result(store, job_id, who))
    try:
        return form.write(motion, job_model(store, job_id, who)), form
    except NotExportable as error:
        raise InvalidField(("format",), f"format={name}: {error}") from None

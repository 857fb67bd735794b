"""/api/jobs: submit, list, read, follow (server-sent events), cancel, result."""

import asyncio
import contextlib
import json
import time
import weakref
from collections.abc import AsyncIterator, Callable

from fastapi import APIRouter, Body, Header, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.exceptions import RequestValidationError
from fastapi.responses import StreamingResponse
from pydantic import ValidationError
from pydantic_core import from_json

from physanim.api import services
from physanim.api.auth import PrincipalDep
from physanim.api.deps import EngineDep, StoreDep
from physanim.api.schemas import ErrorPublic, JobPublic, JobsPublic, ValidationErrorPublic
from physanim.jobs.scheduling import Priority
from physanim.jobs.signals import SAFETY_POLL_S
from physanim.tasks import TaskSpec, parse_spec

MAX_OFFSET = 10**9  # beyond any job count; an offset past a database's integers answered 500
router = APIRouter(prefix="/jobs", tags=["jobs"])
NOT_FOUND = {404: {"model": ErrorPublic, "description": "no such job (or another owner's)"}}
UNAVAILABLE = {503: {"model": ErrorPublic, "description": "the job store or the queue is unavailable; Retry-After "
                                                         "says when to try again (s)"}}
UNAUTHORIZED = {**UNAVAILABLE, 401: {"model": ErrorPublic, "description": "no API key where the server needs one, "
                                                                         "or a key it does not know"}}
POLL_S = 0.1  # without a listener (a store in memory), a stream reads the store this often
KEEPALIVE_S = 15.0
ITERATE_WORDS = ('`{"iteration", "times", "coordinates": {name: [...]}}`: the solver\'s current motion at the '
                 "result's sample times, every few iterations; only the latest is kept, and none after the job")
PRIORITY = ("interactive: a short job a person waits for; it starts before batch jobs, in slots of its own, and is "
            "stopped past PHYSANIM_INTERACTIVE_TIMEOUT_S (120 s). batch: no such limit. Default: interactive where "
            "the spec is surely short (a particle of at most 5000 steps), else batch")


@router.post("", status_code=202, response_model=JobPublic, operation_id="jobs-create",
             responses={**UNAUTHORIZED,
                        413: {"model": ErrorPublic, "description": "the body is over the server's size limit "
                                                                   "(PHYSANIM_MAX_BODY_BYTES, 32 MiB by default)"},
                        422: {"model": ValidationErrorPublic, "description": "the spec is invalid"},
                        429: {"model": ErrorPublic, "description": "over the owner's submission rate or its number "
                                                                   "of unfinished jobs; Retry-After says when to "
                                                                   "try again (s)"}})
async def create_job(request: Request, store: StoreDep, engine: EngineDep, who: PrincipalDep,
                     priority: Priority | None = Query(default=None, description=PRIORITY)) -> JobPublic:  # noqa: B008
    """Queue a task; its spec's `kind` says which. The job belongs to the key's owner."""
    # Read here, parsed and validated in a worker thread: a 20 MB body parsed on the event loop held every
    # other request (health included) for seconds. The key was checked first, so a stranger's body is never
    # parsed at all.
    raw = await request.body()
    spec = await run_in_threadpool(_spec_of, raw)
    await run_in_threadpool(request.app.state.limits.admit, store, who.owner)
    return JobPublic.of(await run_in_threadpool(services.submit_job, store, engine, spec, who, priority))


def _spec_of(raw: bytes) -> object:
    """The body as a task spec, or the 422 FastAPI would give for a body parameter (the same messages)."""
    if not raw.strip():
        raise RequestValidationError([{"type": "missing", "loc": ("body",), "msg": "Field required", "input": None}])
    try:
        data = from_json(raw, allow_inf_nan=True)  # NaN is refused by the specs, with the field named
    except ValueError as error:
        at = next((int(w) for w in str(error).replace(",", " ").split() if w.isdigit()), 0)
        raise RequestValidationError([{"type": "json_invalid", "loc": ("body", at), "msg": "JSON decode error",
                                       "input": {}, "ctx": {"error": str(error)}}], body=raw) from None
    try:
        return parse_spec(data)
    except ValidationError as error:
        errors = [{**e, "loc": ("body", *e["loc"])} for e in error.errors()]
        raise RequestValidationError(errors, body=data) from None


def body_schema() -> APIRouter:
    """A route that is never served, whose only use is the contract: FastAPI writes TaskSpec's schema (and its
    components) for it, which app.py moves onto POST /api/jobs, whose body the route reads itself."""
    contract = APIRouter()

    @contract.post(CONTRACT_PATH, operation_id="jobs-create-body")
    def _body(spec: TaskSpec = Body(..., discriminator="kind")) -> None:  # noqa: B008
        """never called"""

    return contract


CONTRACT_PATH = "/_contract/jobs"


@router.get("", response_model=JobsPublic, operation_id="jobs-list", responses=UNAUTHORIZED)
def list_jobs(store: StoreDep, who: PrincipalDep, offset: int = Query(0, ge=0, le=MAX_OFFSET),
              limit: int = Query(20, ge=1, le=100)) -> JobsPublic:
    """Jobs, newest first: the key owner's own (an admin's or the open server's list: every job)."""
    jobs, count = store.page(offset=offset, limit=limit, owner=who.lists)
    return JobsPublic(data=[JobPublic.of(j) for j in jobs], count=count)


@router.get("/{job_id}", response_model=JobPublic, operation_id="jobs-get", responses=NOT_FOUND | UNAUTHORIZED)
def get_job(store: StoreDep, who: PrincipalDep, job_id: str) -> JobPublic:
    return JobPublic.of(services.get_job(store, job_id, who))


@router.post("/{job_id}/cancel", response_model=JobPublic, operation_id="jobs-cancel",
             responses={**NOT_FOUND, **UNAUTHORIZED, 409: {"model": ErrorPublic, "description": "already finished"}})
def cancel_job(store: StoreDep, engine: EngineDep, who: PrincipalDep, job_id: str) -> JobPublic:
    """Cancel a queued job at once, or stop a running one (stop flag, then kill after a grace period)."""
    return JobPublic.of(services.cancel_job(store, engine, job_id, who))


@router.get("/{job_id}/events", operation_id="jobs-events", responses={
    200: {"content": {"text/event-stream": {}}, "description": "a `job` event whenever an unfinished job's status "
                                                                "changes (queued, running), `progress` events, "
                                                                "`iterate` events while a spacetime solve runs "
                                                                f"({ITERATE_WORDS}), then one `status` event"},
    429: {"model": ErrorPublic, "description": "the owner holds as many open event streams as it may "
                                               "(PHYSANIM_MAX_EVENT_STREAMS); Retry-After says when to try again (s)"},
    **NOT_FOUND, **UNAUTHORIZED})
async def job_events(request: Request, store: StoreDep, who: PrincipalDep, job_id: str,
                     last_event_id: str | None = Header(None)) -> StreamingResponse:
    """Server-sent events: `job` with the job when its status changes while it is unfinished (queued, then
    running: a job builds its solver before its first progress), one `progress` per solver iteration, while a
    spacetime solve runs (kinds solved by IPOPT through spacetime/solve.py: spacetime, jump, transition...) an
    `iterate` every few iterations, then `status` with the final job. An `iterate` is the solver's current
    motion: `{"iteration": k, "times": [s, ...], "coordinates": {name: [value at each time, ...]}}`, at the
    samples the result will have (each time once; m or rad, rounded to 1e-5), no forces. It is sent every
    PHYSANIM_ITERATE_EVERY iterations (2), at most one per PHYSANIM_ITERATE_INTERVAL_S (0.2 s); the store
    keeps only the latest while the job runs (a stream joining late gets that one), and none once it has
    finished: the result replaces it. Pushed as they happen: the stream waits for word of a change
    (jobs/signals.py), it does not poll."""
    await run_in_threadpool(services.get_job, store, job_id, who)  # the stream is the owner's, checked once
    after = _event_id(last_event_id)
    quota = getattr(request.app.state, "streams", None)
    give_back = quota.take(who.owner) if quota is not None else (lambda: None)
    stream = _event_stream(request, store, job_id, after, give_back)
    weakref.finalize(stream, give_back)  # a stream never started (its client gone at once) gives its place back
    return StreamingResponse(stream, media_type="text/event-stream",
                             headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})


def _event_id(header: str | None) -> int:
    """The Last-Event-ID a reconnecting client sends: ASCII digits within the store's integers, else from the
    start (str.isdigit also takes '²', which int() refuses)."""
    if header is None or not (header.isascii() and header.isdigit()) or len(header) > 18:
        return 0
    return int(header)


async def _event_stream(request: Request, store: StoreDep, job_id: str, after: int,
                        give_back: Callable[[], None]) -> AsyncIterator[str]:
    signals = getattr(request.app.state, "signals", None)
    changed = signals.follow(job_id) if signals is not None else None  # before the first read: nothing missed
    quiet, said = 0.0, None
    try:
        while True:
            if changed is not None:
                changed.clear()  # a change from here on wakes the wait below
            job = await run_in_threadpool(services.get_job, store, job_id)  # read before the events: none missed
            if not job.finished and job.status != said:  # queued -> running: a solver build shows as running
                said = job.status
                yield f"event: job\ndata: {JobPublic.of(job).model_dump_json()}\n\n"
            events = await run_in_threadpool(store.events_after, job_id, after)
            for event_id, kind, data in events:
                after = event_id
                if kind in ("progress", "iterate"):
                    yield f"id: {event_id}\nevent: {kind}\ndata: {json.dumps(data)}\n\n"
            if job.finished and len(events) < 500:
                yield f"id: {after}\nevent: status\ndata: {JobPublic.of(job).model_dump_json()}\n\n"
                return
            if len(events) >= 500:
                continue  # more are waiting
            waited = await _wait(changed)
            quiet = 0.0 if events else quiet + waited
            if quiet >= KEEPALIVE_S:
                quiet = 0.0
                yield ": keepalive\n\n"
            if await request.is_disconnected():
                return
    finally:
        if changed is not None:
            signals.unfollow(job_id, changed)
        give_back()


async def _wait(changed: asyncio.Event | None) -> float:
    """Until word of a change, or SAFETY_POLL_S (without a listener: POLL_S); how long it waited (s)."""
    started = time.monotonic()
    if changed is None:
        await asyncio.sleep(POLL_S)
    else:
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(changed.wait(), SAFETY_POLL_S)
    return time.monotonic() - started

"""Public schemas of the API (JobPublic, JobsPublic, ...), apart from the store's rows."""

from datetime import datetime
from typing import Any, Literal

from pydantic import BaseModel, Field

from physanim.jobs.scheduling import Priority
from physanim.jobs.store import Job

JobStatus = Literal["queued", "running", "succeeded", "infeasible", "failed", "cancelled"]


class ProgressPublic(BaseModel):
    iteration: int
    objective: float | None = None
    constraint_violation: float | None = None
    message: str = ""


class JobError(BaseModel):
    code: str = Field(description="e.g. infeasible, iteration_limit, exception, process_died, interrupted, cancelled")
    message: str
    details: dict[str, Any] | None = None


class JobPublic(BaseModel):
    id: str
    kind: str
    status: JobStatus
    created_at: datetime
    started_at: datetime | None = None
    finished_at: datetime | None = None
    progress: ProgressPublic | None = None
    error: JobError | None = None
    spec: dict[str, Any]
    worker: str | None = Field(default=None, description="who runs or ran it, e.g. embedded:HOST:PID or rq:NAME")
    pid: int | None = Field(default=None, description="the process that runs or ran it")
    priority: Priority = Field(default="batch", description="interactive: a short job a person waits for, started "
                               "before batch jobs (and in slots of its own) and stopped past "
                               "PHYSANIM_INTERACTIVE_TIMEOUT_S; batch: everything else")

    @classmethod
    def of(cls, job: Job) -> "JobPublic":
        return cls(id=job.id, kind=job.kind, status=job.status, created_at=job.created_at,  # type: ignore[arg-type]
                   started_at=job.started_at, finished_at=job.finished_at, progress=job.progress,
                   error=job.error, spec=job.spec, worker=job.worker, pid=job.pid, priority=job.priority)


class JobsPublic(BaseModel):
    data: list[JobPublic]
    count: int = Field(description="number of jobs in the store")


class HealthPublic(BaseModel):
    status: Literal["ok", "degraded"] = Field(description="degraded: something the jobs need is down "
                                                          "(`problems` says what); the answer is then a 503")
    version: str
    engine: str
    running_jobs: int | None = Field(description="jobs running now (None when the store does not answer)")
    queued_jobs: int | None = Field(default=None, description="jobs waiting for a worker")
    oldest_queued_s: float | None = Field(default=None, description="how long the oldest queued job has waited (s)")
    workers: int | None = Field(default=None, description="rq: live workers on the queue; embedded: job slots")
    problems: list[str] = Field(default_factory=list, description="what is down, in words")


class FieldError(BaseModel):
    loc: list[str | int]
    field: str = Field(description="dotted path of the field in the request body ('' for the body itself)")
    msg: str = Field(description="what is wrong, in words")
    type: str


class ValidationErrorPublic(BaseModel):
    message: str = Field(description="all problems, one sentence each")
    detail: list[FieldError]


class ErrorPublic(BaseModel):
    detail: str

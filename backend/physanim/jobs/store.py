"""The job store: jobs, their progress events and their results, through SQLAlchemy.

A running spacetime job also keeps its solver's latest iterate, as one `iterate` event that each newer one
replaces (older ones are deleted in the same transaction) and that the job's final status deletes: the
streams show the motion taking shape, and the store holds at most one iterate per running job.

SQLite in WAL mode for the embedded engine (several processes write: the server and each job's
process); the same code runs on PostgreSQL. Every state change is one UPDATE guarded by the
expected current status, so two writers never both win a transition.
"""

import hashlib
import json
import secrets
import uuid
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from sqlalchemy import (
    JSON,
    Boolean,
    DateTime,
    ForeignKey,
    Integer,
    String,
    Text,
    create_engine,
    delete,
    event,
    func,
    insert,
    select,
    update,
)
from sqlalchemy.engine import Engine
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, sessionmaker

from physanim.jobs.scheduling import Priority, Queued
from physanim.jobs.signals import Announcer
from physanim.models.schema import Model

FINISHED = ("succeeded", "infeasible", "failed", "cancelled")
WITH_RESULT = ("succeeded", "infeasible", "failed", "cancelled")


def utcnow() -> datetime:
    return datetime.now(UTC)


class Base(DeclarativeBase):
    pass


class JobRow(Base):
    __tablename__ = "jobs"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    kind: Mapped[str] = mapped_column(String(64), index=True)
    status: Mapped[str] = mapped_column(String(16), index=True)
    spec: Mapped[dict[str, Any]] = mapped_column(JSON)
    progress: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    error: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    cancel_requested: Mapped[bool] = mapped_column(Boolean, default=False)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), index=True)
    started_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    worker: Mapped[str | None] = mapped_column(String(128), nullable=True)
    pid: Mapped[int | None] = mapped_column(Integer, nullable=True)
    owner: Mapped[str | None] = mapped_column(String(64), nullable=True)  # None: submitted to an open server
    priority: Mapped[str] = mapped_column(String(16), default="batch", server_default="batch")  # scheduling.py


class KeyRow(Base):
    """An API key: its owner, and the SHA-256 of its secret (the secret itself is shown once, never stored)."""

    __tablename__ = "api_keys"

    id: Mapped[str] = mapped_column(String(32), primary_key=True)
    owner: Mapped[str] = mapped_column(String(64), index=True)
    digest: Mapped[str] = mapped_column(String(64), unique=True)
    admin: Mapped[bool] = mapped_column(Boolean, default=False)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))
    revoked_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)


@dataclass(frozen=True)
class ApiKey:
    id: str
    owner: str
    admin: bool
    created_at: datetime
    revoked: bool


class EventRow(Base):
    __tablename__ = "job_events"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), index=True)
    type: Mapped[str] = mapped_column(String(16))
    data: Mapped[dict[str, Any]] = mapped_column(JSON)


class ResultRow(Base):
    __tablename__ = "results"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    motion: Mapped[str] = mapped_column(Text)  # the Motion as JSON text, served as it is
    # what a later solve of the same structure starts from (the kind's own typed state, as JSON text)
    warm_start: Mapped[str | None] = mapped_column(Text, nullable=True)


class ModelRow(Base):
    """An imported model, stored by name so that specs in any process (or host) can name it."""

    __tablename__ = "models"

    name: Mapped[str] = mapped_column(String(64), primary_key=True)
    format: Mapped[str] = mapped_column(String(8))
    model: Mapped[str] = mapped_column(Text)  # the physanim Model as JSON text
    warnings: Mapped[list[str]] = mapped_column(JSON)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))


@dataclass(frozen=True)
class StoredModel:
    name: str
    format: str
    model: Model
    warnings: list[str]
    created_at: datetime


@dataclass(frozen=True)
class Job:
    """A plain snapshot of a job row; nothing here talks to the database."""

    id: str
    kind: str
    status: str
    spec: dict[str, Any]
    progress: dict[str, Any] | None
    error: dict[str, Any] | None
    cancel_requested: bool
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    worker: str | None
    pid: int | None
    owner: str | None = None
    priority: Priority = "batch"

    @property
    def finished(self) -> bool:
        return self.status in FINISHED


def _snapshot(row: JobRow) -> Job:
    def aware(value: datetime | None) -> datetime | None:  # SQLite drops the zone; we store UTC
        return value if value is None or value.tzinfo else value.replace(tzinfo=UTC)

    return Job(id=row.id, kind=row.kind, status=row.status, spec=row.spec, progress=row.progress, error=row.error,
               cancel_requested=row.cancel_requested, created_at=aware(row.created_at),
               started_at=aware(row.started_at), finished_at=aware(row.finished_at), worker=row.worker,
               pid=row.pid, owner=row.owner, priority=row.priority)  # type: ignore[arg-type]


def make_engine(url: str) -> Engine:
    if url.startswith("sqlite"):
        path = url.split("///", 1)[-1]
        if path and path != ":memory:":
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        engine = create_engine(url, connect_args={"timeout": 30, "check_same_thread": False})

        @event.listens_for(engine, "connect")
        def _pragmas(dbapi_connection: Any, _record: Any) -> None:
            cursor = dbapi_connection.cursor()
            cursor.execute("PRAGMA journal_mode=WAL")
            cursor.execute("PRAGMA synchronous=NORMAL")
            cursor.execute("PRAGMA busy_timeout=30000")
            cursor.execute("PRAGMA foreign_keys=ON")
            cursor.close()

        return engine
    return create_engine(url, pool_pre_ping=True)


def is_job_id(text: str) -> bool:
    """Whether text can be a job's id: what `create` makes (uuid4().hex, 32 lowercase hex digits)."""
    return len(text) == 32 and all(c in "0123456789abcdef" for c in text)


class JobStore:
    """All reads and writes of jobs. Safe to use from several processes at once."""

    def __init__(self, url: str):
        self.url = url
        self.engine = make_engine(url)
        self._session = sessionmaker(self.engine, expire_on_commit=False)
        self.announcer = Announcer(url)  # every change of a job is said to the event streams following it

    def migrate(self) -> None:
        """Bring the schema to the newest migration (Alembic); safe to call at every start-up."""
        from alembic import command
        from alembic.config import Config

        config = Config()
        config.set_main_option("script_location", str(Path(__file__).with_name("migrations")))
        config.set_main_option("sqlalchemy.url", self.url.replace("%", "%%"))
        command.upgrade(config, "head")

    def close(self) -> None:
        self.engine.dispose()

    # -- creating and reading
    def create(self, kind: str, spec: dict[str, Any], owner: str | None = None, priority: Priority = "batch") -> Job:
        job = Job(id=uuid.uuid4().hex, kind=kind, status="queued", spec=spec, progress=None, error=None,
                  cancel_requested=False, created_at=utcnow(), started_at=None, finished_at=None, worker=None,
                  pid=None, owner=owner, priority=priority)
        # one Core INSERT: the ORM's unit of work costs more than the insert itself on every POST /api/jobs
        with self.engine.begin() as connection:
            connection.execute(insert(JobRow).values(id=job.id, kind=kind, status=job.status, spec=spec,
                                                     created_at=job.created_at, cancel_requested=False, owner=owner,
                                                     priority=priority))
        return job

    def get(self, job_id: str) -> Job | None:
        if not is_job_id(job_id):  # a NUL byte or a 10 kB string never reaches the database (PostgreSQL
            return None  # refuses NUL in text: that was a 500)
        with self._session() as s:
            row = s.get(JobRow, job_id)
            return None if row is None else _snapshot(row)

    def page(self, *, offset: int = 0, limit: int = 20, owner: str | None = None) -> tuple[list[Job], int]:
        """Jobs newest first: every job, or only `owner`'s."""
        where = [] if owner is None else [JobRow.owner == owner]
        with self._session() as s:
            rows = s.scalars(select(JobRow).where(*where).order_by(JobRow.created_at.desc(), JobRow.id.desc())
                             .offset(offset).limit(limit)).all()
            count = s.scalar(select(func.count()).select_from(JobRow).where(*where)) or 0
            return [_snapshot(r) for r in rows], int(count)

    def unfinished_count(self, owner: str | None) -> int:
        """Queued and running jobs of an owner (None: of the open server's clients)."""
        mine = JobRow.owner.is_(None) if owner is None else JobRow.owner == owner
        with self._session() as s:
            return int(s.scalar(select(func.count()).select_from(JobRow)
                                .where(mine, JobRow.status.in_(("queued", "running")))) or 0)

    def with_status(self, status: str, *, limit: int = 100, created_before: datetime | None = None) -> list[Job]:
        """Jobs in this status, oldest first, in one query (optionally only those created before a time)."""
        query = select(JobRow).where(JobRow.status == status)
        if created_before is not None:
            query = query.where(JobRow.created_at < created_before)
        with self._session() as s:
            return [_snapshot(r) for r in s.scalars(query.order_by(JobRow.created_at).limit(limit)).all()]

    def count_with_status(self, status: str) -> int:
        with self._session() as s:
            return int(s.scalar(select(func.count()).select_from(JobRow).where(JobRow.status == status)) or 0)

    def queue_summary(self) -> tuple[int, datetime | None]:
        """How many jobs are queued, and when the oldest of them was submitted."""
        with self._session() as s:
            count, oldest = s.execute(select(func.count(), func.min(JobRow.created_at))
                                      .where(JobRow.status == "queued")).one()
        if oldest is not None and oldest.tzinfo is None:
            oldest = oldest.replace(tzinfo=UTC)
        return int(count or 0), oldest

    def queue(self, *, limit: int = 1000) -> list[Queued]:
        """The queued jobs, oldest first, as the scheduler reads them (no spec: a spec may be megabytes)."""
        with self._session() as s:
            rows = s.execute(select(JobRow.id, JobRow.owner, JobRow.priority, JobRow.created_at)
                             .where(JobRow.status == "queued").order_by(JobRow.created_at).limit(limit)).all()
        return [Queued(r.id, r.owner, r.priority, r.created_at) for r in rows]

    def ids_with_status(self, status: str, *, limit: int = 100) -> list[str]:
        with self._session() as s:
            return list(s.scalars(select(JobRow.id).where(JobRow.status == status)
                                  .order_by(JobRow.created_at).limit(limit)).all())

    # -- transitions (each returns whether it happened)
    def _transition(self, job_id: str, expected: tuple[str, ...], **values: Any) -> bool:
        with self._session.begin() as s:
            done = s.execute(update(JobRow).where(JobRow.id == job_id, JobRow.status.in_(expected)).values(**values))
            if done.rowcount != 1:
                return False
            self.announcer.during(s.connection(), job_id)
        self.announcer.after(job_id)
        return True

    def claim(self, job_id: str, worker: str) -> bool:
        """queued -> running, for exactly one claimant."""
        return self._transition(job_id, ("queued",), status="running", started_at=utcnow(), worker=worker)

    def cancel_queued(self, job_id: str) -> bool:
        return self._transition(job_id, ("queued",), status="cancelled", finished_at=utcnow(),
                                error={"code": "cancelled", "message": "cancelled before it started", "details": None})

    def request_cancel(self, job_id: str) -> bool:
        return self._transition(job_id, ("running",), cancel_requested=True)

    def finish(self, job_id: str, status: str, *, error: dict[str, Any] | None = None,
               motion_json: str | None = None, warm_start_json: str | None = None) -> bool:
        """running -> a final status, with the result (and the warm-start state) written in the same transaction."""
        with self._session.begin() as s:
            done = s.execute(update(JobRow).where(JobRow.id == job_id, JobRow.status == "running")
                             .values(status=status, error=error, finished_at=utcnow()))
            if done.rowcount != 1:
                return False
            if motion_json is not None:
                s.merge(ResultRow(job_id=job_id, motion=motion_json, warm_start=warm_start_json))
            s.add(EventRow(job_id=job_id, type="status", data={"status": status}))
            s.execute(delete(EventRow).where(EventRow.job_id == job_id, EventRow.type == "iterate"))
            self.announcer.during(s.connection(), job_id)
        self.announcer.after(job_id)
        return True

    def fail_running(self, job_id: str, code: str, message: str) -> bool:
        return self.finish(job_id, "failed", error={"code": code, "message": message, "details": None})

    def set_pid(self, job_id: str, pid: int) -> None:
        """Record which process runs the job (for operators, and for tests that kill it)."""
        self._transition(job_id, ("running",), pid=pid)

    def requeue(self, job_id: str) -> bool:
        return self._transition(job_id, ("running",), status="queued", started_at=None, worker=None, pid=None,
                                cancel_requested=False)

    # -- progress and results
    def add_progress(self, job_id: str, progress: dict[str, Any] | list[dict[str, Any]], *,
                     iterate: dict[str, Any] | None = None) -> None:
        """One progress report, or several in order (one transaction: a batch costs about what one does); with
        `iterate`, the solver's current iterate, after them, in place of the one written before."""
        reports = progress if isinstance(progress, list) else [progress]
        if not reports:
            return
        # Core statements in one transaction: a solver reports every iteration, and the ORM's unit of
        # work cost more than the two statements themselves
        # only while it runs: a job process orphaned by a killed server must not write into a job that was
        # since marked interrupted
        with self.engine.begin() as connection:
            done = connection.execute(update(JobRow).where(JobRow.id == job_id, JobRow.status == "running")
                                      .values(progress=reports[-1]))
            if done.rowcount != 1:
                return
            connection.execute(insert(EventRow), [{"job_id": job_id, "type": "progress", "data": r} for r in reports])
            if iterate is not None:
                connection.execute(delete(EventRow).where(EventRow.job_id == job_id, EventRow.type == "iterate"))
                connection.execute(insert(EventRow).values(job_id=job_id, type="iterate", data=iterate))
            self.announcer.during(connection, job_id)
        self.announcer.after(job_id)

    def events_after(self, job_id: str, after_id: int, *, limit: int = 500) -> list[tuple[int, str, dict[str, Any]]]:
        with self._session() as s:
            rows = s.execute(select(EventRow.id, EventRow.type, EventRow.data)
                             .where(EventRow.job_id == job_id, EventRow.id > after_id)
                             .order_by(EventRow.id).limit(limit)).all()
            return [(int(r[0]), str(r[1]), r[2]) for r in rows]

    def result_json(self, job_id: str) -> str | None:
        if not is_job_id(job_id):
            return None
        with self._session() as s:
            row = s.get(ResultRow, job_id)
            return None if row is None else row.motion

    def warm_start_json(self, job_id: str) -> tuple[str, str] | None:
        """(the job's kind, the warm-start state it left as JSON text), if it left one."""
        if not is_job_id(job_id):
            return None
        with self._session() as s:
            row = s.execute(select(JobRow.kind, ResultRow.warm_start).join(ResultRow, ResultRow.job_id == JobRow.id)
                            .where(JobRow.id == job_id)).first()
            return None if row is None or row[1] is None else (str(row[0]), str(row[1]))

    # -- API keys
    def add_key(self, owner: str, *, admin: bool = False, secret: str | None = None) -> tuple[ApiKey, str]:
        """A new key for `owner` (a random secret unless one is given): the key and its secret, which is
        shown once; the store keeps its SHA-256 only."""
        secret = secret or "pa_" + secrets.token_urlsafe(32)
        key = ApiKey(id=uuid.uuid4().hex, owner=owner, admin=admin, created_at=utcnow(), revoked=False)
        with self.engine.begin() as connection:
            connection.execute(insert(KeyRow).values(id=key.id, owner=owner, digest=key_digest(secret), admin=admin,
                                                     created_at=key.created_at))
        return key, secret

    def key_of(self, secret: str) -> ApiKey | None:
        """The live key whose secret this is."""
        with self._session() as s:
            row = s.scalars(select(KeyRow).where(KeyRow.digest == key_digest(secret),
                                                 KeyRow.revoked_at.is_(None))).first()
            return None if row is None else _key(row)

    def keys(self) -> list[ApiKey]:
        with self._session() as s:
            return [_key(r) for r in s.scalars(select(KeyRow).order_by(KeyRow.created_at))]

    def revoke_key(self, key_id: str) -> bool:
        with self._session.begin() as s:
            done = s.execute(update(KeyRow).where(KeyRow.id == key_id, KeyRow.revoked_at.is_(None))
                             .values(revoked_at=utcnow()))
            return done.rowcount == 1

    # -- imported models
    def add_model(self, name: str, format: str, model: Model, warnings: list[str]) -> bool:
        """Store an imported model under its name; False (nothing stored) when the name is taken."""
        try:
            with self.engine.begin() as connection:
                connection.execute(insert(ModelRow).values(name=name, format=format, model=model.model_dump_json(),
                                                           warnings=warnings, created_at=utcnow()))
        except IntegrityError:
            return False
        return True

    def stored_model(self, name: str) -> StoredModel | None:
        with self._session() as s:
            row = s.get(ModelRow, name)
            return None if row is None else _stored(row)

    def stored_models(self) -> list[StoredModel]:
        """Every stored model, by name."""
        with self._session() as s:
            return [_stored(r) for r in s.scalars(select(ModelRow).order_by(ModelRow.name))]


def key_digest(secret: str) -> str:
    return hashlib.sha256(secret.encode("utf-8", "surrogatepass")).hexdigest()


def _key(row: KeyRow) -> ApiKey:
    created = row.created_at if row.created_at.tzinfo else row.created_at.replace(tzinfo=UTC)
    return ApiKey(row.id, row.owner, bool(row.admin), created, row.revoked_at is not None)


def _stored(row: ModelRow) -> StoredModel:
    created = row.created_at if row.created_at.tzinfo else row.created_at.replace(tzinfo=UTC)
    return StoredModel(row.name, row.format, Model.model_validate_json(row.model), list(row.warnings), created)


def dumps(data: Any) -> str:
    """JSON with no NaN or infinity (they are not JSON)."""
    return json.dumps(data, allow_nan=False, separators=(",", ":"))

"""The engine named by settings."""

from physanim.jobs.store import JobStore
from physanim.settings import Settings


def make_job_engine(store: JobStore, settings: Settings):  # noqa: ANN201 (EmbeddedEngine | RQEngine)
    if settings.engine == "rq":
        from physanim.jobs.rq_engine import RQEngine

        return RQEngine(store, settings)
    from physanim.jobs.embedded import EmbeddedEngine

    return EmbeddedEngine(store, settings)

"""The FastAPI app factory: store, engine and routes wired once; the page served at /."""

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from fastapi.staticfiles import StaticFiles

from physanim import __version__
from physanim.api.auth import StreamQuota, SubmitLimits, announce_access
from physanim.api.body_limit import BodyLimit
from physanim.api.errors import install_error_handlers
from physanim.api.routes import bodies, graphs, health, jobs, models, packed, tasks
from physanim.api.stored_models import stored_lookup
from physanim.jobs.engines import make_job_engine
from physanim.jobs.signals import Listener
from physanim.jobs.store import JobStore
from physanim.models.library import use_stored_models
from physanim.settings import Settings, get_settings
from physanim.tasks import KINDS


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or get_settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        store = JobStore(settings.database_url or "")
        store.migrate()
        announce_access(store, settings)
        engine = make_job_engine(store, settings)
        engine.start()
        signals = Listener(settings.database_url or "")  # one per process: it wakes the event streams
        signals.start()
        app.state.store, app.state.engine, app.state.signals = store, engine, signals
        use_stored_models(stored_lookup(store))  # a spec may name an imported model; submission puts it inline
        try:
            yield
        finally:
            use_stored_models(None)
            signals.stop()
            engine.stop()
            store.close()

    app = FastAPI(title="physanim", version=__version__, lifespan=lifespan,
                  description="Control of physically-based animation: submit a task as JSON, follow the job, "
                              "fetch the Motion.")
    app.state.settings = settings
    app.state.limits = SubmitLimits(settings.submit_rate_per_minute, settings.max_unfinished_jobs)
    app.state.streams = StreamQuota(settings.max_event_streams)
    install_error_handlers(app, sorted(KINDS))
    app.add_middleware(BodyLimit, limit=settings.max_body_bytes)
    app.include_router(health.router, prefix="/api")
    app.include_router(jobs.router, prefix="/api")
    app.include_router(packed.router, prefix="/api")  # GET /api/jobs/{id}/result, as JSON or packed
    app.include_router(tasks.router, prefix="/api")
    app.include_router(models.router, prefix="/api")
    app.include_router(bodies.router, prefix="/api")
    app.include_router(graphs.router, prefix="/api")
    _declare_job_body(app)
    if settings.frontend_dir.is_dir():
        app.mount("/", StaticFiles(directory=settings.frontend_dir, html=True), name="studio")
    return app


def _declare_job_body(app: FastAPI) -> None:
    """POST /api/jobs reads its body itself (off the event loop); its schema in the contract is the one FastAPI
    writes for a TaskSpec body parameter, taken from a route that only the contract sees."""

    def openapi() -> dict:
        if app.openapi_schema is None:
            schema = get_openapi(title=app.title, version=app.version, description=app.description,
                                 routes=[*app.routes, *jobs.body_schema().routes])
            body = schema["paths"].pop(jobs.CONTRACT_PATH)["post"]["requestBody"]
            post = schema["paths"]["/api/jobs"]["post"]
            responses = post.pop("responses")
            post |= {"requestBody": body, "responses": responses}  # in FastAPI's order
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]

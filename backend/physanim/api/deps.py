"""FastAPI dependencies: the store and the engine live on the app's state."""

from typing import Annotated

from fastapi import Depends, Request

from physanim.api.services import Engine
from physanim.jobs.store import JobStore


def _store(request: Request) -> JobStore:
    return request.app.state.store


def _engine(request: Request) -> Engine:
    return request.app.state.engine


StoreDep = Annotated[JobStore, Depends(_store)]
EngineDep = Annotated[Engine, Depends(_engine)]

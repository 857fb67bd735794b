"""/api/tasks: the task kinds this server solves, with the JSON schema of each spec."""

from typing import Any

from fastapi import APIRouter
from pydantic import BaseModel

from physanim.api.errors import NotFound
from physanim.api.schemas import ErrorPublic
from physanim.tasks import KINDS

router = APIRouter(prefix="/tasks", tags=["tasks"])


class TaskKind(BaseModel):
    kind: str
    title: str
    description: str
    spec_schema: dict[str, Any]


def _kind(kind: str) -> TaskKind:
    spec = KINDS[kind].spec
    doc = (spec.__doc__ or "").strip()
    return TaskKind(kind=kind, title=kind.replace("_", " "), description=doc, spec_schema=spec.model_json_schema())


@router.get("", response_model=list[TaskKind], operation_id="tasks-list")
def list_tasks() -> list[TaskKind]:
    """Every task kind, with its spec's JSON schema (for forms that edit a spec)."""
    return [_kind(kind) for kind in KINDS]


@router.get("/{kind}", response_model=TaskKind, operation_id="tasks-get",
            responses={404: {"model": ErrorPublic, "description": "no task kind of that name"}})
def get_task(kind: str) -> TaskKind:
    """One task kind, with its spec's JSON schema."""
    if kind not in KINDS:
        raise NotFound(f"no task kind {kind!r}; known kinds: {', '.join(KINDS)}")
    return _kind(kind)

"""GET /api/health: whether the jobs can run, and what waits: the store, the queue, the workers."""

from fastapi import APIRouter
from fastapi.responses import JSONResponse

from physanim.api import services
from physanim.api.deps import EngineDep, StoreDep
from physanim.api.schemas import HealthPublic

router = APIRouter(tags=["health"])


@router.get("/health", response_model=HealthPublic, operation_id="health-get", responses={
    503: {"model": HealthPublic, "description": "degraded: the job store, Redis or every worker is down "
                                                "(`problems` names it)"}})
def health(store: StoreDep, engine: EngineDep) -> HealthPublic | JSONResponse:
    report = services.health(store, engine)
    if report.status == "ok":
        return report
    return JSONResponse(report.model_dump(mode="json"), status_code=503)

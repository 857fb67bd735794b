from fastapi import APIRouter

from physanim import __version__
from physanim.api.deps import EngineDep
from physanim.api.schemas import HealthPublic

router = APIRouter(tags=["health"])


@router.get("/health", response_model=HealthPublic, operation_id="health-get")
def health(engine: EngineDep) -> HealthPublic:
    return HealthPublic(status="ok", version=__version__, engine=engine.name, running_jobs=engine.running_count())

"""GET /api/jobs/{id}/result?format=json|packed|<export>: the Motion as stored JSON, packed for the page
(physanim/motion/packing.py says how), or written for other tools in one of the export formats
(physanim/motion/export: csv, bvh, ...) as a download. Results never change once a job has finished, so
every form may be cached for good.

Wiring (app.py): include this router before jobs.router, which it replaces for this path:
`app.include_router(packed.router, prefix="/api")`; format=json serves the stored text as before.
"""

import json
from typing import Annotated, Literal

from fastapi import APIRouter, Query
from fastapi.responses import Response

from physanim import cache
from physanim.api import services
from physanim.api.auth import PrincipalDep
from physanim.api.deps import StoreDep
from physanim.api.schemas import ErrorPublic
from physanim.motion import Motion
from physanim.motion.export import FORMATS
from physanim.motion.packing import MEDIA_TYPE as PACKED_MEDIA_TYPE
from physanim.motion.packing import pack_motion

router = APIRouter(prefix="/jobs", tags=["jobs"])
IMMUTABLE = {"Cache-Control": "private, max-age=31536000, immutable"}
# the query's allowed values, fixed when the app is built: every registered export format appears
FormatName = Literal[("json", "packed", *FORMATS)]  # type: ignore[valid-type]
EXPORTS = ", ".join(f"{f.name}: {f.suffix[1:].upper()} ({f.media_type})" for f in FORMATS.values())


@cache.cached("api.packed", size=8)
def _packed(job_id: str, text: str) -> bytes:
    return pack_motion(json.loads(text))


@router.get("/{job_id}/result", operation_id="jobs-result", responses={
    200: {"model": Motion, "description": "the Motion (JSON), packed with format=packed, or a download in an "
          f"export format ({EXPORTS})",
          "content": {PACKED_MEDIA_TYPE: {}} | {f.media_type: {} for f in FORMATS.values()}},
    401: {"model": ErrorPublic, "description": "no API key where the server needs one, or an unknown key"},
    503: {"model": ErrorPublic, "description": "the job store is unavailable; Retry-After says when to try again"},
    404: {"model": ErrorPublic, "description": "no such job (or another owner's), or it finished without a result"},
    409: {"model": ErrorPublic, "description": "not finished yet"},
    422: {"description": "an unknown format, or a motion this format cannot hold (format=bvh of a task "
          "without an articulated model: it has no skeleton)"}})
def job_result(store: StoreDep, who: PrincipalDep, job_id: str, format: Annotated[FormatName, Query(  # noqa: A002
        description="json: the Motion as stored; packed: its number series as binary arrays; "
        f"or an export format as a file: {EXPORTS}")] = "json") -> Response:
    """The Motion of a finished job (also of an infeasible one: its last iterate)."""
    if format in FORMATS:
        data, form = services.export_result(store, job_id, format, who)
        disposition = {"Content-Disposition": f'attachment; filename="{job_id}{form.suffix}"'}
        return Response(data, media_type=form.media_type, headers=IMMUTABLE | disposition)
    text = services.job_result(store, job_id, who)
    if format == "json":
        return Response(text, media_type="application/json", headers=IMMUTABLE)
    return Response(_packed(job_id, text), media_type=PACKED_MEDIA_TYPE, headers=IMMUTABLE)

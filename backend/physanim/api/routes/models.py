"""/api/models: the built-in figures, as summaries, as model JSON, and exported as MJCF."""

from fastapi import APIRouter
from fastapi.responses import Response
from pydantic import BaseModel, Field

from physanim.api.errors import NotFound
from physanim.api.schemas import ErrorPublic
from physanim.models import Model, UnknownModelError, list_models, load_model, to_mjcf

router = APIRouter(prefix="/models", tags=["models"])
NOT_FOUND = {404: {"model": ErrorPublic, "description": "no built-in model of that name"}}


class ModelSummary(BaseModel):
    name: str
    description: str
    planar: bool = Field(description="moves in the x-y plane only")
    bodies: int = Field(description="number of bodies")
    dofs: int = Field(description="degrees of freedom (generalized velocities)")
    coordinates: int = Field(description="generalized coordinates (a quaternion counts four)")
    actuators: int


def _model(name: str) -> Model:
    try:
        return load_model(name)
    except UnknownModelError as err:
        raise NotFound(str(err)) from err


@router.get("", response_model=list[ModelSummary], operation_id="models-list")
def list_builtin_models() -> list[ModelSummary]:
    """Every built-in model, in brief; a spec's `model` may name any of them."""
    return [ModelSummary(name=m.name, description=m.description, planar=m.planar, bodies=len(m.bodies), dofs=m.nv,
                         coordinates=m.nq, actuators=m.nu) for m in map(load_model, list_models())]


@router.get("/{name}", response_model=Model, operation_id="models-get", responses=NOT_FOUND)
def get_model(name: str) -> Model:
    """The whole model: bodies, joints, masses, inertias, contact points, actuators, display geometry."""
    return _model(name)


@router.get("/{name}/mjcf", operation_id="models-mjcf", response_class=Response,
            responses={200: {"content": {"application/xml": {}}, "description": "the model as MJCF (MuJoCo XML)"},
                       **NOT_FOUND})
def get_model_mjcf(name: str) -> Response:
    """The model exported as MJCF, MuJoCo's format (see docs/dynamics.md for what carries over)."""
    return Response(to_mjcf(_model(name)), media_type="application/xml",
                    headers={"Content-Disposition": f'inline; filename="{name}.xml"'})

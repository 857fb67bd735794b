"""/api/models: the built-in and the stored (imported) figures, as summaries, as model JSON, exported as MJCF;
and importing MJCF or URDF."""

from typing import Annotated, Literal

from fastapi import APIRouter, File, Form, UploadFile
from fastapi.responses import Response
from pydantic import BaseModel, Field

from physanim.api import stored_models
from physanim.api.auth import PrincipalDep
from physanim.api.deps import StoreDep
from physanim.api.schemas import ErrorPublic, ValidationErrorPublic
from physanim.models import Model, to_mjcf
from physanim.models.coordinates import ModelCoordinates, coordinates
from physanim.models.importers import MAX_BYTES
from physanim.models.schema import Name

router = APIRouter(prefix="/models", tags=["models"])
NOT_FOUND = {404: {"model": ErrorPublic, "description": "no built-in or stored model of that name"}}
# storing a model is a write every owner then sees: on a server that requires keys it needs one (reads stay public)
KEYED = {401: {"model": ErrorPublic, "description": "no API key where the server needs one, or a key it does not "
                                                     "know"}}
Point = tuple[float, float, float]


class ModelSummary(BaseModel):
    name: str
    description: str
    planar: bool = Field(description="moves in the x-y plane only")
    bodies: int = Field(description="number of bodies")
    dofs: int = Field(description="degrees of freedom (generalized velocities)")
    coordinates: int = Field(description="generalized coordinates (a quaternion counts four)")
    actuators: int
    stored: bool = Field(default=False, description="imported and stored (false: a built-in)")


class ModelImport(BaseModel):
    """A model file to import (docs/models.md says what carries over)."""

    format: Literal["mjcf", "urdf"]
    text: str = Field(min_length=1, description="the file's text (at most 2 MB); files it includes or meshes are "
                      "not at hand")
    name: Name | None = Field(default=None, description="the name to store it under; default the file's")
    contacts: dict[Name, list[Point]] | None = Field(
        default=None, description="contact points by body name, in the imported body's frame (m); default the "
                                  "lowest points of the colliding shapes of the leaf bodies")


class ModelImported(BaseModel):
    model: Model
    warnings: list[str] = Field(description="what did not carry over, and what was approximated")


@router.get("", response_model=list[ModelSummary], operation_id="models-list")
def list_all_models(store: StoreDep) -> list[ModelSummary]:
    """Every built-in model, then every stored one, in brief; a spec's `model` may name any of them."""
    return [ModelSummary(name=m.name, description=m.description, planar=m.planar, bodies=len(m.bodies), dofs=m.nv,
                         coordinates=m.nq, actuators=m.nu, stored=s)
            for m, s in ((x.model, x.stored) for x in stored_models.all_models(store))]


@router.post("", status_code=201, response_model=ModelImported, operation_id="models-import", responses={
    **KEYED,
    409: {"model": ErrorPublic, "description": "the name is taken"},
    413: {"model": ErrorPublic, "description": "the file is over 2 MB"},
    422: {"model": ValidationErrorPublic, "description": "the file cannot be imported: where and why"}})
def import_model(store: StoreDep, _who: PrincipalDep, body: ModelImport) -> ModelImported:
    """Import an MJCF or URDF file and store the model under its name, usable by name in every task."""
    model, warnings = stored_models.import_and_store(store, body.format, body.text, name=body.name,
                                                     contacts=_lists(body.contacts))
    return ModelImported(model=model, warnings=warnings)


@router.post("/file", status_code=201, response_model=ModelImported, operation_id="models-import-file", responses={
    **KEYED,
    409: {"model": ErrorPublic, "description": "the name is taken"},
    413: {"model": ErrorPublic, "description": "the file is over 2 MB"},
    422: {"model": ValidationErrorPublic, "description": "the file cannot be imported: where and why"}})
def import_model_file(
        store: StoreDep,
        _who: PrincipalDep,
        file: Annotated[UploadFile, File(description="an MJCF (.xml) or URDF (.urdf) file, at most 2 MB",
                                         json_schema_extra={"minLength": 1})],
        format: Annotated[Literal["mjcf", "urdf"] | None, Form(  # noqa: A002 (the form field's name)
            description="default: urdf for a .urdf file, else mjcf")] = None,
        name: Annotated[Name | None, Form(description="default: the file's model name")] = None,
        contacts: Annotated[str | None, Form(description="JSON: contact points by body name, as in POST "
                                                         "/api/models")] = None) -> ModelImported:
    """Import an uploaded MJCF or URDF file (a form with the file), as POST /api/models does with its text."""
    model, warnings = stored_models.import_upload(store, file.file.read(MAX_BYTES + 1), file.filename or "",
                                                  format=format, name=name, contacts=contacts)
    return ModelImported(model=model, warnings=warnings)


def _lists(contacts: dict[str, list[Point]] | None) -> dict[str, list[list[float]]] | None:
    return None if contacts is None else {k: [list(p) for p in v] for k, v in contacts.items()}


@router.get("/{name}", response_model=Model, operation_id="models-get", responses=NOT_FOUND)
def get_model(store: StoreDep, name: str) -> Model:
    """The whole model: bodies, joints, masses, inertias, contact points, actuators, display geometry."""
    return stored_models.find_model(store, name)


@router.get("/{name}/coordinates", response_model=ModelCoordinates, operation_id="models-coordinates",
            responses=NOT_FOUND)
def get_model_coordinates(store: StoreDep, name: str) -> ModelCoordinates:
    """Each coordinate and velocity by name, in order: its joint, kind, unit, range and neutral value (what a
    state's fields and sliders show)."""
    return coordinates(stored_models.find_model(store, name))


@router.get("/{name}/mjcf", operation_id="models-mjcf", response_class=Response,
            responses={200: {"content": {"application/xml": {}}, "description": "the model as MJCF (MuJoCo XML)"},
                       **NOT_FOUND})
def get_model_mjcf(store: StoreDep, name: str) -> Response:
    """The model exported as MJCF, MuJoCo's format (see docs/dynamics.md for what carries over)."""
    return Response(to_mjcf(stored_models.find_model(store, name)), media_type="application/xml",
                    headers={"Content-Disposition": f'inline; filename="{name}.xml"'})

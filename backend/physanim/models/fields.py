"""What specs and declarations say about a model: the model itself (a built-in's name or inline), and
states given by coordinate name.

Conventions (docs/dynamics.md): q and v follow the model's coordinate and velocity names
(`Model.coordinate_names()`, `Model.velocity_names()`); a state given as a mapping names some of
them (the others neutral, or at rest), given as a list has one value per name.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator, PlainSerializer, ValidationInfo

from physanim.models.library import list_models, load_model, stored_model
from physanim.models.schema import Model

StateGiven = dict[str, float] | list[float] | None
# A JSON-schema extension on a field keyed by the model's coordinates ("q") or velocities ("v"): the studio draws
# it as one row per coordinate the server declares (GET /api/models/{name}/coordinates), never by its name
COORDINATES: dict[str, Any] = {"x-coordinates": "q"}
VELOCITIES: dict[str, Any] = {"x-coordinates": "v"}


def scene_slider(low: float, high: float) -> dict[str, Any]:
    """A number the studio also offers as a slider over the 3D view, for the scalars a user tries values of while
    watching the motion (releasing it re-solves). Its range [low, high] lies inside the field's bounds: the values
    worth trying, not every value the server accepts."""
    return {"x-scene": {"widget": "slider", "min": low, "max": high}}

SeriesLayout = Literal["samples", "columns", "keyframes"]


def time_series(layout: SeriesLayout, *, motion: Literal["coordinates", "forces"], times: str | None = None,
           qualified_by: str | None = None, min_samples: int = 1) -> dict[str, Any]:
    """A JSON-schema extension on a field that holds signals over time, so the studio's curve editor finds them
    from the schema (never by a field's name) and edits their points in time and value:

    - "samples": the field is `{times: [...], values: {name: [one per time]}}` (tasks/fields.py Samples);
    - "columns": the field is `{name: [one per time]}` on the times of the sibling field `times`;
    - "keyframes": the field is `{name: {keyframes: [{time, value: [...]}], ...}}` (control/paths.py).

    `motion`: the group of the Motion ("coordinates" or "forces") whose series of that name shows what the signal
    did; `qualified_by`: the field of the object holding this one whose value prefixes that name ("arm.shoulder");
    `min_samples`: the fewest points the task accepts (a point deleted below it is refused on the page)."""
    out: dict[str, Any] = {"layout": layout, "motion": motion, "min_samples": min_samples}
    if times is not None:
        out["times"] = times
    if qualified_by is not None:
        out["qualified_by"] = qualified_by
    return {"x-series": out}


def _resolve_model(value: Any) -> Any:
    """A built-in or stored model's name becomes that model; anything else is validated as an inline Model."""
    if isinstance(value, str):
        known = list_models()
        if value in known:
            return load_model(value)
        stored = stored_model(value)
        if stored is None:
            raise ValueError(f"there is no built-in model named {value!r} and no stored one; built-in models: "
                             f"{', '.join(known)} (or import one, or give a whole model inline)")
        return stored
    return value


def _model_as_given(model: Model) -> Any:
    """A built-in model left as it is serializes back to its name, so stored specs stay short; any other model
    (a stored one too) is written whole, so the job never depends on the model store."""
    if model.name in list_models() and model == load_model(model.name):
        return model.name
    return model.model_dump(mode="json")


def inline_if_stored(value: Any) -> Any:
    """For specs whose `model` keeps a built-in's name (spacetime, transition): a stored model's name becomes the
    model itself, so the job carries it inline; anything else is left as it is."""
    if isinstance(value, str) and value not in list_models():
        stored = stored_model(value)
        if stored is not None:
            return stored
    return value


ModelRef = Annotated[
    Model,
    BeforeValidator(_resolve_model, json_schema_input_type=str | Model),
    PlainSerializer(_model_as_given, return_type=str | dict),
]


def check_names(given: Iterable[str] | None, known: Sequence[str], what: str) -> None:
    """Raise a ValueError (a 422 on the calling field) for names (a list, or a mapping's keys) the model does
    not have."""
    unknown = [n for n in (given or {}) if n not in known]
    if unknown:
        raise ValueError(f"{', '.join(map(repr, unknown))} {'is' if len(unknown) == 1 else 'are'} not "
                         f"{what} of this model; known: {', '.join(known)}")


def check_vector(value: Mapping[str, float] | Sequence[float] | None, known: Sequence[str], what: str) -> None:
    """A state given by name must use known names; given as an array, it needs one entry per name."""
    if value is None:
        return
    if isinstance(value, Mapping):
        check_names(value, known, what)
    elif len(value) != len(known):
        raise ValueError(f"give {len(known)} values ({', '.join(known)}), or a mapping from name to value; "
                         f"got {len(value)}")


def checked_initial_state(value: StateGiven, info: ValidationInfo) -> StateGiven:
    """A field validator for a spec's `q0` and `v0` (after its `model`): names the model knows,
    coordinates for q0 and velocities for v0, and a q0 that makes a configuration (no zero quaternion).

    Use: `_initial_state = field_validator("q0", "v0")(checked_initial_state)`."""
    if (model := info.data.get("model")) is not None:
        if info.field_name == "q0":
            check_vector(value, model.coordinate_names(), "a coordinate")
            configuration(model, value)
        else:
            check_vector(value, model.velocity_names(), "a velocity")
    return value


def configuration(model: Model, value: StateGiven) -> np.ndarray:
    """q from a mapping (coordinates not named stay at the neutral configuration) or an array; unit quaternions."""
    q = model.neutral_configuration()
    if isinstance(value, Mapping):
        names = model.coordinate_names()
        for name, x in value.items():
            q[names.index(name)] = x
    elif value is not None:
        q = np.asarray(value, dtype=float)
    return normalize_quaternions(model, q)


def normalize_quaternions(model: Model, q: np.ndarray) -> np.ndarray:
    """q (one state or a batch) with each quaternion scaled to unit length (a ValueError for a zero one)."""
    q = np.array(q, dtype=float)
    for i in model.quaternion_starts():
        norm = np.linalg.norm(q[..., i:i + 4], axis=-1, keepdims=True)
        if np.any(norm < 1e-9):
            raise ValueError(f"the quaternion {model.coordinate_names()[i][:-3]} has zero length")
        q[..., i:i + 4] /= norm
    return q


def velocity(model: Model, value: StateGiven) -> np.ndarray:
    """v from a mapping (velocities not named are zero) or an array."""
    v = np.zeros(model.nv)
    if isinstance(value, Mapping):
        names = model.velocity_names()
        for name, x in value.items():
            v[names.index(name)] = x
    elif value is not None:
        v = np.asarray(value, dtype=float)
    return v

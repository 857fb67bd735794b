"""What the model routes call: the built-ins and the stored (imported) models side by side, and importing.

An import is checked whole before anything is stored: a file the importer refuses, a name a built-in
or a stored model already has, is an error and the store is unchanged.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from pydantic import TypeAdapter, ValidationError

from physanim.api.errors import Conflict, InvalidField, NotFound, TooLarge
from physanim.jobs.store import JobStore
from physanim.models.importers import MAX_BYTES, Contacts, Format, ModelImportError, import_model
from physanim.models.library import list_models, load_model
from physanim.models.schema import Model


@dataclass(frozen=True)
class Listed:
    model: Model
    stored: bool


def all_models(store: JobStore) -> list[Listed]:
    """The built-ins, then the stored models, by name."""
    return [Listed(load_model(n), False) for n in list_models()] + \
        [Listed(s.model, True) for s in store.stored_models()]


def find_model(store: JobStore, name: str) -> Model:
    if name in list_models():
        return load_model(name)
    stored = store.stored_model(name)
    if stored is None:
        names = list_models() + [s.name for s in store.stored_models()]
        raise NotFound(f"there is no built-in or stored model named '{name}'; known: {', '.join(names)}")
    return stored.model


def import_and_store(store: JobStore, format: Format, text: str, *, name: str | None = None,
                     contacts: Contacts | None = None, path: Path | None = None) -> tuple[Model, list[str]]:
    """Import the file's text and store the model under its name (the request's, else the file's); `path`, for a
    file read from disk, lets the parser find the files it includes."""
    size = len(text.encode())
    if size > MAX_BYTES:
        raise TooLarge(f"the file has {size} bytes; at most {MAX_BYTES} are accepted")
    try:
        imported = import_model(format, text, name=name, contacts=contacts, path=path)
    except ModelImportError as error:
        raise InvalidField(("text",) if contacts is None or "contacts" not in str(error) else ("contacts",),
                           str(error)) from None
    model = imported.model
    if model.name in list_models():
        raise Conflict(f"'{model.name}' is a built-in model's name; give the import another `name`")
    if not store.add_model(model.name, format, model, imported.warnings):
        raise Conflict(f"a stored model is already named '{model.name}'; give the import another `name`")
    return model, imported.warnings


def import_upload(store: JobStore, data: bytes, filename: str, *, format: Format | None, name: str | None,
                  contacts: str | None) -> tuple[Model, list[str]]:
    """An uploaded file (its bytes, read up to one past the limit) imported as `import_and_store` does; the
    format from the file's suffix unless given, contacts as JSON text."""
    if len(data) > MAX_BYTES:
        raise TooLarge(f"the file is over {MAX_BYTES} bytes; at most {MAX_BYTES} are accepted")
    try:
        text = data.decode()
    except UnicodeDecodeError as err:
        raise InvalidField(("file",), f"the file is not UTF-8 text ({err.reason} at byte {err.start})") from err
    points = None
    if contacts is not None:
        try:
            points = TypeAdapter(dict[str, list[tuple[float, float, float]]]).validate_json(contacts)
        except ValidationError as err:
            raise InvalidField(("contacts",), "contacts must be JSON: {body name: [[x, y, z], ...]} ("
                               f"{err.errors()[0]['msg']})") from err
    chosen = format or ("urdf" if filename.lower().endswith(".urdf") else "mjcf")
    try:
        return import_and_store(store, chosen, text, name=name, contacts=None if points is None else
                                {k: [list(p) for p in v] for k, v in points.items()})
    except InvalidField as error:
        if error.loc != ("text",):
            raise
        raise InvalidField(("file",), error.message) from None  # the form's field holds the file, not a text


def stored_lookup(store: JobStore) -> Callable[[str], Model | None]:
    """The store's models by name, for models.library.use_stored_models (the API app, the CLI's solve)."""

    def lookup(name: str) -> Model | None:
        stored = store.stored_model(name)
        return None if stored is None else stored.model

    return lookup

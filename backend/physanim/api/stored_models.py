"""What the model routes call: the built-ins and the stored (imported) models side by side, and importing.

An import is checked whole before anything is stored: a file the importer refuses, a name a built-in
or a stored model already has, is an error and the store is unchanged.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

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


def stored_lookup(store: JobStore) -> Callable[[str], Model | None]:
    """The store's models by name, for models.library.use_stored_models (the API app, the CLI's solve)."""

    def lookup(name: str) -> Model | None:
        stored = store.stored_model(name)
        return None if stored is None else stored.model

    return lookup

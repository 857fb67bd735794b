"""The built-in characters: JSON files in builtin/, loaded and validated on demand; and the stored
(imported) models, which a process that opens the job store makes findable by name here.

The stored models live in the job store (jobs/store.py), which this layer cannot import: the
process that opens the store (the API app, the CLI) registers its lookup with
`use_stored_models`. A spec names a stored model as it names a built-in; validating the spec at
submission puts the whole model inline, so the job's stored spec (and the worker that runs it,
on any host) needs no lookup.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources

from physanim import cache
from physanim.models.schema import Model

_PACKAGE = "physanim.models.builtin"
StoredLookup = Callable[[str], Model | None]
_stored: list[StoredLookup] = []  # at most one: the lookup of the store this process opened


class UnknownModelError(LookupError):
    """No built-in model has this name (the API maps it to 404)."""

    def __init__(self, name: str):
        super().__init__(f"there is no built-in model named '{name}'; known: {', '.join(list_models())}")
        self.name = name


def list_models() -> list[str]:
    """Names of the built-in models, sorted."""
    return sorted(f.name.removesuffix(".json") for f in resources.files(_PACKAGE).iterdir() if f.name.endswith(".json"))


def load_model(name: str) -> Model:
    """The built-in model `name`, validated. Each call returns a fresh copy, safe to modify."""
    return _load(name).model_copy(deep=True)


@cache.cached("models.builtin", size=64)
def _load(name: str) -> Model:
    if name not in list_models():
        raise UnknownModelError(name)
    text = resources.files(_PACKAGE).joinpath(f"{name}.json").read_text()
    return Model.model_validate(json.loads(text))


def use_stored_models(lookup: StoredLookup | None) -> None:
    """Make the stored models findable by name (a spec's `model`); None forgets them."""
    _stored.clear()
    if lookup is not None:
        _stored.append(lookup)


def stored_model(name: str) -> Model | None:
    """The stored model `name`, if this process has a store and it holds one."""
    return _stored[0](name) if _stored else None

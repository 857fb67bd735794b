"""Shared fixtures: every built-in model, and a throwaway cache for compiled functions."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from physanim.models import Model, list_models, load_model


@pytest.fixture(autouse=True, scope="session")
def _compile_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Compiled functions go to a fresh cache, so no test depends on an earlier run."""
    mp = pytest.MonkeyPatch()
    mp.setenv("PHYSANIM_CACHE_DIR", str(tmp_path_factory.mktemp("casadi-cache")))
    yield
    mp.undo()


@pytest.fixture(params=list_models())
def model(request: pytest.FixtureRequest) -> Model:
    return load_model(request.param)

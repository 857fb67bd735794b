"""A throwaway cache for compiled functions, so no unit test depends on an earlier run."""

from collections.abc import Iterator

import pytest


@pytest.fixture(autouse=True, scope="session")
def _compile_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    mp = pytest.MonkeyPatch()
    mp.setenv("PHYSANIM_CACHE_DIR", str(tmp_path_factory.mktemp("casadi-cache")))
    yield
    mp.undo()

"""A fresh SQLite job store per test, migrated as the server would."""

from collections.abc import Iterator
from pathlib import Path

import pytest

from physanim.jobs.store import JobStore


@pytest.fixture
def store(tmp_path: Path) -> Iterator[JobStore]:
    store = JobStore(f"sqlite:///{tmp_path / 'jobs.sqlite3'}")
    store.migrate()
    yield store
    store.close()

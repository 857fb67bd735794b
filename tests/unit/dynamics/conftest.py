"""Shared fixtures: every built-in model (the compile cache is tests/unit/conftest.py's)."""

from __future__ import annotations

import pytest

from physanim.models import Model, list_models, load_model


@pytest.fixture(params=list_models())
def model(request: pytest.FixtureRequest) -> Model:
    return load_model(request.param)

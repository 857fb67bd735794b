"""openapi.yaml is generated from the app; this fails when the committed file drifts."""

from pathlib import Path

from physanim.api.openapi import openapi_yaml

REPO = Path(__file__).resolve().parents[2]


def test_committed_openapi_matches_the_app() -> None:
    committed = (REPO / "openapi.yaml").read_text()
    assert committed == openapi_yaml(), "openapi.yaml drifted: run `make openapi` and commit it"

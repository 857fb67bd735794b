"""The OpenAPI contract as YAML, generated from the app (openapi.yaml is this, committed)."""

import yaml

from physanim.api.app import create_app


def openapi_yaml() -> str:
    schema = create_app().openapi()
    return yaml.safe_dump(schema, sort_keys=False, allow_unicode=True, width=100)

"""Regenerate openapi.yaml from the app: python scripts/gen_openapi.py"""

from pathlib import Path

from physanim.api.openapi import openapi_yaml

if __name__ == "__main__":
    target = Path(__file__).resolve().parents[1] / "openapi.yaml"
    target.write_text(openapi_yaml())
    print(f"wrote {target}")

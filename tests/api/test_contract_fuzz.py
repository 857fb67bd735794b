"""schemathesis over openapi.yaml against a live server, on both engines: generated requests, valid and
invalid, to every operation, each answer checked against the contract (status codes it lists, response
schemas, content types, headers, the Allow of a 405, a 4xx for schema-violating data and for a missing
or invalid key) and for server errors. Keys are required, as deployed.

Bounded to stay a test, not a campaign: 10 examples per operation, a fixed seed, 75 s per engine; jobs it
submits stop after 5 s. Left out: `positive_data_acceptance` (a schema-valid request refused), which fails
by design wherever the server checks what a schema cannot say (a model name that is not a model, MJCF text
that is not MJCF, a seam outside its clip); those refusals are 422s naming the field, which the other
checks hold to the contract.
"""

import subprocess
import sys
from pathlib import Path

import yaml
from support import REPO

ADMIN = "contract-fuzz-admin-key"
BUDGET_S = 75
METHODS = ("get", "put", "post", "delete", "patch")


def test_every_operation_answers_as_the_contract_says(deployment_factory, tmp_path: Path) -> None:  # noqa: ANN001
    d = deployment_factory(PHYSANIM_REQUIRE_KEYS="1", PHYSANIM_ADMIN_KEY=ADMIN, PHYSANIM_JOB_TIMEOUT_S="5",
                           PHYSANIM_INTERACTIVE_TIMEOUT_S="5", PHYSANIM_SUBMIT_RATE_PER_MINUTE="100000",
                           PHYSANIM_MAX_UNFINISHED_JOBS="100000")
    command = [sys.executable, "-m", "schemathesis.cli", "run", str(REPO / "openapi.yaml"), "--url", d.url,
               "-H", f"Authorization: Bearer {ADMIN}", "--max-examples", "10", "--seed", "1",
               "--max-time", str(BUDGET_S), "--exclude-checks", "positive_data_acceptance", "--no-color",
               "--workers", "1"]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=BUDGET_S + 240)
    out = done.stdout + done.stderr
    assert done.returncode == 0, out[-12000:]
    contract = yaml.safe_load((REPO / "openapi.yaml").read_text())
    operations = sum(1 for item in contract["paths"].values() for method in item if method in METHODS)
    assert f"Tested: {operations}" in out, out[-3000:]  # every operation was reached

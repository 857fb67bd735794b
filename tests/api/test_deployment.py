"""docker-compose.yml, checked against the Compose specification by docker-compose itself
(no Docker engine runs on these machines, so nothing is started)."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
COMPOSE = shutil.which("docker-compose")


SECRETS = {"POSTGRES_PASSWORD": "pg-secret-1", "REDIS_PASSWORD": "redis-secret-2",
           "PHYSANIM_ADMIN_KEY": "admin-key-of-the-test-3"}


def compose_config(path: Path, env: dict[str, str] | None = SECRETS) -> subprocess.CompletedProcess:
    if COMPOSE is None:
        pytest.fail("docker-compose is missing: `make test` installs Debian's docker-compose")
    base = {k: v for k, v in os.environ.items() if k not in SECRETS}
    return subprocess.run([COMPOSE, "-f", str(path), "config"], capture_output=True, text=True, timeout=60,
                          cwd=path.parent, env=base | (env or {}))


def test_the_compose_file_is_valid_and_scales_workers() -> None:
    done = compose_config(REPO / "docker-compose.yml")
    assert done.returncode == 0, done.stderr
    config = yaml.safe_load(done.stdout)
    services = config["services"]
    assert set(services) == {"api", "worker", "worker-interactive", "redis", "postgres"}
    for name, service in services.items():
        assert "healthcheck" in service, f"{name} has no health check"
    worker = services["worker"]
    assert "ports" not in worker and "container_name" not in worker  # what would stop --scale worker=4
    assert worker["command"] == ["physanim", "worker"]
    # one worker keeps a slot for the short jobs a person waits for (the priority classes)
    assert services["worker-interactive"]["command"] == ["physanim", "worker", "--interactive-only"]
    for name in ("api", "worker", "worker-interactive"):
        env = services[name]["environment"]
        assert env["PHYSANIM_ENGINE"] == "rq" and env["PHYSANIM_DATABASE_URL"].startswith("postgresql")
    assert {"redis-data", "postgres-data"} <= set(config["volumes"])
    assert services["api"]["depends_on"]["postgres"]["condition"] == "service_healthy"
    # secrets from the environment, keys required
    for name in ("api", "worker", "worker-interactive"):
        env = services[name]["environment"]
        assert env["PHYSANIM_REQUIRE_KEYS"] == "1" and env["PHYSANIM_ADMIN_KEY"] == SECRETS["PHYSANIM_ADMIN_KEY"]
        assert SECRETS["POSTGRES_PASSWORD"] in env["PHYSANIM_DATABASE_URL"]
        assert SECRETS["REDIS_PASSWORD"] in env["PHYSANIM_REDIS_URL"]
    assert services["postgres"]["environment"]["POSTGRES_PASSWORD"] == SECRETS["POSTGRES_PASSWORD"]
    assert SECRETS["REDIS_PASSWORD"] in services["redis"]["command"]
    assert services["worker"]["healthcheck"]["test"] == ["CMD", "physanim", "worker", "--check"]
    assert "compiled-functions" in config["volumes"]
    dockerfile = (REPO / "Dockerfile").read_text()
    assert "\nUSER physanim\n" in dockerfile  # not root
    ignored = (REPO / ".dockerignore").read_text().split()
    assert "**/node_modules" in ignored and ".venv" in ignored and ".env" in ignored
    text = (REPO / "docker-compose.yml").read_text()
    assert "physanim:physanim@" not in text and "POSTGRES_PASSWORD: physanim" not in text  # no default secrets


def test_the_compose_file_refuses_to_start_without_its_secrets() -> None:
    done = compose_config(REPO / "docker-compose.yml", env={})
    assert done.returncode != 0 and "set " in done.stderr, done.stderr


def test_the_validator_rejects_a_broken_file(tmp_path: Path) -> None:
    broken = yaml.safe_load((REPO / "docker-compose.yml").read_text())
    broken["services"]["worker"]["replicas_typo"] = 4
    path = tmp_path / "docker-compose.yml"
    path.write_text(json.dumps(broken))
    done = compose_config(path)
    assert done.returncode != 0 and "replicas_typo" in done.stderr

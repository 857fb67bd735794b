"""`physanim import-model FILE`: the file's path lets MuJoCo find what it includes; the model lands in the store."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from physanim.jobs.store import JobStore

suite = pytest.importorskip("dm_control.suite")


def _cli(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PHYSANIM_DATA_DIR": str(tmp_path), "PHYSANIM_DATABASE_URL": ""}
    env.pop("PHYSANIM_DATABASE_URL")
    return subprocess.run([sys.executable, "-m", "physanim.cli", "import-model", *args], env=env,
                          capture_output=True, text=True, timeout=120)


def test_a_suite_file_with_includes_is_imported_and_stored_once(tmp_path: Path) -> None:
    path = Path(suite.__file__).parent / "cartpole.xml"  # includes ./common/skybox.xml and friends
    done = _cli(tmp_path, str(path), "--name", "my_cartpole")
    assert done.returncode == 0, done.stderr
    assert "stored 'my_cartpole' (2 bodies, 2 DOFs, 1 actuators)" in done.stderr
    store = JobStore(f"sqlite:///{tmp_path / 'physanim.sqlite3'}")
    stored = store.stored_model("my_cartpole")
    store.close()
    assert stored is not None and stored.format == "mjcf" and stored.model.nv == 2
    again = _cli(tmp_path, str(path), "--name", "my_cartpole")
    assert again.returncode == 2 and "already named 'my_cartpole'" in again.stderr


def test_solve_finds_a_stored_model_by_name_and_says_when_there_is_none(tmp_path: Path) -> None:
    """`physanim solve` runs without a server, but a spec may still name a model imported on this machine."""
    path = Path(suite.__file__).parent / "cartpole.xml"
    assert _cli(tmp_path, str(path), "--name", "my_cartpole").returncode == 0
    spec = tmp_path / "spec.json"
    spec.write_text('{"kind": "simulate", "model": "my_cartpole", "duration": 0.2, "dt": 0.001, "contact": false}')
    env = {**os.environ, "PHYSANIM_DATA_DIR": str(tmp_path)}
    env.pop("PHYSANIM_DATABASE_URL", None)
    out = tmp_path / "motion.csv"
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "solve", str(spec), "-o", str(out)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert out.read_text().splitlines()[0].startswith("t [s],")
    elsewhere = {**env, "PHYSANIM_DATA_DIR": str(tmp_path / "empty")}  # no store there: none is created
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "solve", str(spec)], env=elsewhere,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2 and "no built-in model named 'my_cartpole' and no stored one" in done.stderr
    assert not (tmp_path / "empty").exists()

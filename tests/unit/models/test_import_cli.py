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

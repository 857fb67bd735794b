"""The page's pure modules (playback: Motion -> keyframe tracks; spec paths; commands), run by
node's own test runner so they stay plain ES modules with no test framework to install."""

import shutil
import subprocess
from pathlib import Path

import pytest

FRONTEND = Path(__file__).resolve().parents[2] / "frontend"


def test_frontend_node_tests():
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed")
    if not (FRONTEND / "node_modules" / "three").is_dir():
        pytest.fail("frontend/node_modules is missing: run `npm ci` in frontend/")
    files = sorted(str(p.relative_to(FRONTEND)) for p in (FRONTEND / "tests").glob("*.test.js"))
    assert files, "no frontend tests found"
    run = subprocess.run([node, "--test", *files], cwd=FRONTEND, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]

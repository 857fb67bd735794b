"""The dynamics examples run with `physanim solve` and mean what they say."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = sorted(p.name for p in (REPO / "examples").glob("*.json") if p.name.startswith(("simulate_", "inverse_",
                                                                                             "hybrid_")))


def test_there_are_examples_of_each_kind() -> None:
    assert {name.split("_")[0] for name in EXAMPLES} == {"simulate", "inverse", "hybrid"}
    assert "simulate_double_pendulum.json" in EXAMPLES


@pytest.mark.parametrize("example", EXAMPLES)
def test_an_example_runs_with_the_cli(example: str, tmp_path: Path) -> None:
    out = tmp_path / "motion.json"
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "solve", str(REPO / "examples" / example),
                           "-o", str(out)], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert done.returncode == 0, done.stderr
    assert "physanim: succeeded" in done.stderr
    motion = json.loads(out.read_text())
    spec = json.loads((REPO / "examples" / example).read_text())
    assert motion["kind"] == spec["kind"] and motion["solver"]["status"] == "succeeded"
    assert motion["times"] and set(motion["bodies"]) == {b["name"] for b in motion["model"]["bodies"]}
    validity = motion["validity"]
    assert validity.get("equations_of_motion_residual", 0.0) < 1e-9
    if example == "simulate_double_pendulum.json":
        assert validity["energy_drift_relative"] < 1e-6  # passive, RK4 at 1 ms over 10 s
    if example == "inverse_biped_squat.json":  # feet flat on the ground all along: the ground explains it all
        assert validity["unexplained_base_force_N"] < 1e-8 and validity["unexplained_base_moment_Nm"] < 1e-8
        normal = sum(np.asarray(v) for k, v in motion["forces"].items() if k.endswith(":normal"))
        assert np.all(normal > 0)

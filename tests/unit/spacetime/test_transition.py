"""Transitions between given motions: too short a transition reported infeasible by name, clips checked
against the model. The examples' seams, physics and baselines are tested on the Motion their jobs return
(tests/api/test_control_points_api.py), so each example is solved once in the suite."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from pydantic import ValidationError

from physanim import tasks

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_a_transition_shorter_than_physics_allows_is_infeasible_by_name(tmp_path: Path) -> None:
    """Run as a job runs, in a process of its own: IPOPT's linear solver keeps what it learnt (its pivot
    tolerance) from one solve to the next in a process, so an infeasible problem met after others may
    end at the iteration limit instead of being detected."""
    spec = {**json.loads((EXAMPLES / "transition_hops.json").read_text()), "duration": 0.05}
    (tmp_path / "short.json").write_text(json.dumps(spec))
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "solve", str(tmp_path / "short.json"), "-o",
                           str(tmp_path / "motion.json")], capture_output=True, text=True, timeout=300)
    motion = json.loads((tmp_path / "motion.json").read_text())
    assert motion["solver"]["status"] == "infeasible", done.stderr
    names = {v["name"].split()[0] for v in motion["violated_constraints"]}
    assert names & {"dynamics", "contact_acceleration", "contact_position", "torque_limits"}, names
    assert "infeasible" in done.stderr and "worst: dynamics" in done.stderr


def test_bad_clips_are_refused_by_field() -> None:
    spec = json.loads((EXAMPLES / "transition_hops.json").read_text())
    lacking = {**spec, "first": {**spec["first"], "coordinates": {k: v for k, v in spec["first"]["coordinates"].items()
                                                                   if k != "knee"}}}
    for bad, loc, words in ((lacking, ("first", "coordinates"), "the clip lacks knee"),
                            ({**spec, "first": {**spec["first"], "leave": 5.0}}, ("first", "leave"),
                             "5.0 s is outside the clip"),
                            ({**spec, "second": {**spec["second"], "enter": 9.0}}, ("second", "enter"),
                             "9.0 s is outside the clip")):
        with pytest.raises(ValidationError) as caught:
            tasks.parse_spec(bad)
        (error,) = caught.value.errors()
        assert error["loc"][-len(loc):] == loc and words in error["msg"]
    with pytest.raises(ValidationError, match="give a job id, or times and coordinates"):
        tasks.parse_spec({**spec, "first": {"leave": 0.5}})

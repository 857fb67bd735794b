"""The hopper's move_forward(v) and `locomotion` with "creature": "hopper": the shipped table holds its speeds
(at grid points and between them), a script of speeds and rests is followed, seek arrives and stays, a fall
is a failure, and bad specs name their field. Speeds are measured from the simulation (base_x travel)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.control.graph.locomotion import run_legged
from physanim.control.graph.skills import shipped_table
from physanim.tasks import locomotion

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def hopper(**fields: object) -> locomotion.LocomotionSpec:
    return locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "creature": "hopper", **fields})


def speed(motion: object, start: float, end: float) -> float:
    """Mean forward speed (m/s) of the body over [start, end] s."""
    t, x = np.array(motion.times), np.array(motion.coordinates["base_x"])
    a, b = np.interp([start, end], t, x)
    return float((b - a) / (end - start))


def test_the_shipped_table_covers_rest_to_its_top_speed_and_mirrors_backwards() -> None:
    table = shipped_table("hopper")
    low, high = table.velocity_range()
    assert low == 0.0 and high >= 1.5
    forward, backward = table.parameters(0.8), table.parameters(-0.8)
    assert backward["speed"] == -forward["speed"] and backward["placement_gain"] == forward["placement_gain"]
    with pytest.raises(ValueError, match="outside the table's range"):
        table.parameters(high + 0.1)


# grid points (0.5, 1.0) and interpolated speeds between them (0.5625, 1.1875, 1.6875)
@pytest.mark.parametrize("v", [0.5, 0.5625, 1.0, 1.1875, 1.6875])
def test_move_forward_holds_its_speed_within_ten_percent(v: float) -> None:
    motion = locomotion.solve(hopper(duration=30, script=[{"command": "move_forward", "velocity": v,
                                                           "duration": 30}])).motion
    assert motion.solver.status == "succeeded" and motion.validity["fell"] == 0.0
    measured = speed(motion, 10.0, 30.0)  # after settling: the ramp and a few hops
    assert abs(measured - v) <= 0.1 * v, f"{measured:.3f} m/s for {v} m/s"
    assert motion.validity["move_forward_speed_error_max"] < 0.1


def test_a_script_of_speeds_and_rests_is_followed() -> None:
    spec = tasks.parse_spec(json.loads((EXAMPLES / "locomotion_hopper_script.json").read_text()))
    motion = locomotion.solve(spec).motion
    assert motion.solver.status == "succeeded"
    start = 0.0
    for command in spec.script:
        end = start + command.duration
        measured = speed(motion, (start + end) / 2, end)  # the second half of each command
        if command.command == "rest":
            assert abs(measured) < 0.05, f"{measured:.3f} m/s while resting at {start} s"
        else:
            assert abs(measured - command.velocity) <= 0.1 * command.velocity, (start, measured)
        start = end
    assert motion.validity["move_forward_speed_error_max"] < 0.1 and motion.validity["rest_speed_max_mps"] < 0.05
    assert set(np.unique(motion.forces["command"])) == {0.0, 1.0}
    assert max(motion.forces["commanded_velocity"]) == 1.5
    assert motion.graph is not None and motion.graph.states[0] == "flight" and len(motion.graph.switches) > 100
    assert {"contact:foot:normal", "hip_motor", "leg_thrust"} <= set(motion.forces)


@pytest.mark.parametrize("target", [4.0, -2.5])  # ahead, and behind (the mirror image of the table)
def test_seek_hops_to_the_target_and_stays_there(target: float) -> None:
    spec = hopper(duration=40, seek={"target": target, "velocity": 1.0, "arrive_radius": 0.3, "hold": 6.0})
    motion = locomotion.solve(spec).motion
    v = motion.validity
    assert motion.solver.status == "succeeded" and v["arrived"] == 1.0 and v["fell"] == 0.0
    assert v["final_distance_to_target_m"] < 0.3
    assert v["max_distance_after_arrival_m"] < 0.3 + 0.05  # it rocks about 0.1 m hopping in place
    assert motion.times[-1] == pytest.approx(v["arrival_time_s"] + 6.0, abs=0.11)
    assert motion.handles[0].bind == {"x": "seek.target"} and motion.handles[0].position[0] == target


def test_a_fall_is_a_failed_run_saying_so() -> None:
    """A table that lets the command jump (20 m/s^2 instead of its 1) tips the hopper over."""
    table = shipped_table("hopper").model_copy(update={"acceleration": 20.0})
    spec = hopper(duration=10, script=[{"command": "move_forward", "velocity": 1.75, "duration": 10}])
    motion = run_legged(spec, table)
    assert motion.solver.status == "failed" and "fell" in motion.solver.return_status
    assert motion.validity["fell"] == 1.0 and motion.times[-1] < 10.0


@pytest.mark.parametrize(("fields", "where", "words"), [
    ({"script": [{"command": "move_forward", "velocity": 2.5, "duration": 5}]}, ("script",), "outside the hopper's"),
    ({"seek": {"target": 3.0, "velocity": 2.5}}, ("seek",), "outside the hopper's"),
    ({"script": [{"command": "turn", "velocity": 1.0, "angle": 1.0}]}, ("script",), "cannot turn"),
    ({"seek": {"target": [1.0, 2.0]}}, ("seek", "target"), "valid number"),
    ({"creature": "kangaroo", "script": [{"command": "rest", "duration": 1}]}, ("creature",), "'hopper'"),
    ({"dt": 0.002, "script": [{"command": "rest", "duration": 1}]}, (), "calibrated with dt"),
])
def test_bad_specs_name_their_field(fields: dict, where: tuple, words: str) -> None:
    with pytest.raises(ValidationError) as raised:
        hopper(**fields)
    errors = raised.value.errors()
    assert any(tuple(e["loc"]) == where and words in e["msg"] for e in errors), errors


def test_the_swimmers_specs_are_unchanged() -> None:
    for name in ("locomotion_seek.json", "locomotion_script.json"):
        spec = tasks.parse_spec(json.loads((EXAMPLES / name).read_text()))
        assert spec.creature == "swimmer" and (spec.seek is None or len(spec.seek.target) == 2)
    with pytest.raises(ValidationError) as raised:
        locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "seek": {"target": [1.0, float("nan")]}})
    assert [tuple(e["loc"]) for e in raised.value.errors()] == [("seek", "target", 1)]

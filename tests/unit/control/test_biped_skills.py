"""The planar biped's move_forward(v) and `locomotion` with "creature": "biped": the shipped table of the
simbicon_walk graph's numbers holds its speeds (at grid points and between them, after the ramp and the walk
have settled), a script of speeds and rests is followed, seek walks to the target and stops there, a fall is a
failure saying so, and bad specs name their field. Speeds are measured from the simulation (base_x travel)."""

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


def biped(**fields: object) -> locomotion.LocomotionSpec:
    return locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "creature": "biped", **fields})


def speed(motion: object, start: float, end: float) -> float:
    """Mean forward speed (m/s) of the hips over [start, end] s."""
    t, x = np.array(motion.times), np.array(motion.coordinates["base_x"])
    a, b = np.interp([start, end], t, x)
    return float((b - a) / (end - start))


def test_the_shipped_table_covers_stepping_in_place_to_1_m_s_forward_only() -> None:
    table = shipped_table("biped")
    assert table.velocity_range() == (0.0, 1.0) and table.command_range() == (0.1, 1.0)
    assert table.signed_range() == (0.0, 1.0)  # not its own mirror image: no backward walk
    assert set(table.parameters(0.55)) == {"dt0", "torso_target"}
    at = {e.velocity: e.parameters for e in table.move_forward}
    assert table.parameters(0.55)["dt0"] == pytest.approx((at[0.5]["dt0"] + at[0.6]["dt0"]) / 2)
    with pytest.raises(ValueError, match="outside the table's range"):
        table.parameters(-0.2)


# grid points (0.1, 1.0) and speeds between them (0.15, 0.35, 0.65: the worst of the check, 0.95)
@pytest.mark.parametrize("v", [0.1, 0.15, 0.35, 0.65, 0.95, 1.0])
def test_move_forward_holds_its_speed_within_ten_percent(v: float) -> None:
    motion = locomotion.solve(biped(duration=25, script=[{"command": "move_forward", "velocity": v,
                                                          "duration": 25}])).motion
    assert motion.solver.status == "succeeded" and motion.validity["fell"] == 0.0
    measured = speed(motion, 12.0, 25.0)  # after the ramp and the walk's own settling (from its start at 0.3 m/s)
    assert abs(measured - v) <= 0.1 * v, f"{measured:.3f} m/s for {v} m/s"
    assert motion.validity["max_pitch_rad"] < 0.45 and motion.validity["min_height_m"] > 0.85


def test_a_script_of_speeds_and_a_rest_is_followed() -> None:
    spec = tasks.parse_spec(json.loads((EXAMPLES / "locomotion_biped_script.json").read_text()))
    motion = locomotion.solve(spec).motion
    assert motion.solver.status == "succeeded" and motion.validity["fell"] == 0.0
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
    assert max(motion.forces["commanded_velocity"]) == 1.0 and max(motion.forces["reference_velocity"]) == 1.0
    assert motion.graph is not None and motion.graph.states[0] == "state0" and len(motion.graph.switches) > 150
    assert {"hip_l_motor", "knee_r_motor", "contact:heel_l:normal"} <= set(motion.forces)
    # resting, it steps in place: the states still cycle (SIMBICON's states 0 and 2 end on a timer)
    rest = [s for s in motion.graph.switches if 35.0 <= s.time <= 40.0]
    assert len(rest) >= 10


@pytest.mark.parametrize(("target", "velocity"), [(3.0, 1.0), (1.2, 0.5)])
def test_seek_walks_to_the_target_and_stops_near_it(target: float, velocity: float) -> None:
    spec = biped(duration=30, seek={"target": target, "velocity": velocity, "arrive_radius": 0.2, "hold": 5.0})
    motion = locomotion.solve(spec).motion
    v, x = motion.validity, np.array(motion.coordinates["base_x"])
    assert motion.solver.status == "succeeded" and v["arrived"] == 1.0 and v["fell"] == 0.0
    assert v["final_distance_to_target_m"] < 0.1
    assert x.max() < target + 0.1  # it does not walk past (it cannot walk back)
    assert v["max_distance_after_arrival_m"] < 0.2 + 0.01
    assert abs(speed(motion, motion.times[-1] - 2.0, motion.times[-1])) < 0.05  # stopped: stepping in place
    assert motion.times[-1] == pytest.approx(v["arrival_time_s"] + 5.0, abs=0.11)
    assert motion.handles[0].bind == {"x": "seek.target"} and motion.handles[0].position[0] == target


def test_a_fall_is_a_failed_run_saying_so() -> None:
    """A table whose fast entries lean the torso 0.6 rad forward tips the biped over."""
    table = shipped_table("biped")
    for entry in table.move_forward:
        if entry.velocity >= 0.8:
            entry.parameters["torso_target"] = -0.6
    motion = run_legged(biped(duration=10, script=[{"command": "move_forward", "velocity": 1.0, "duration": 10}]),
                        table)
    assert motion.solver.status == "failed" and motion.solver.return_status.startswith("the biped fell at t = ")
    assert motion.validity["fell"] == 1.0 and motion.times[-1] < 5.0
    said = float(motion.solver.return_status.split("t = ")[1].split(" s")[0])
    assert said > 1.0 and motion.times[-1] - 0.11 <= said <= motion.times[-1]  # when, in the run's own time
    assert shipped_table("biped").parameters(1.0)["torso_target"] > -0.3  # the shipped one is untouched


@pytest.mark.parametrize(("fields", "where", "words"), [
    ({"script": [{"command": "move_forward", "velocity": 1.5, "duration": 5}]}, ("script",), "outside the biped's"),
    ({"script": [{"command": "move_forward", "velocity": 0.05, "duration": 5}]}, ("script",), "[0.1, 1.0]"),
    ({"seek": {"target": 3.0, "velocity": 1.2}}, ("seek",), "outside the biped's"),
    ({"seek": {"target": -2.0}}, ("seek",), "forward only"),
    ({"script": [{"command": "turn", "velocity": 0.5, "angle": 1.0}]}, ("script",), "cannot turn"),
    ({"seek": {"target": [1.0, 2.0]}}, ("seek", "target"), "valid number"),
    ({"creature": "centaur", "script": [{"command": "rest", "duration": 1}]}, ("creature",), "'biped'"),
    ({"integrator": "euler", "script": [{"command": "rest", "duration": 1}]}, (), "calibrated with dt"),
])
def test_bad_specs_name_their_field(fields: dict, where: tuple, words: str) -> None:
    with pytest.raises(ValidationError) as raised:
        biped(**fields)
    errors = raised.value.errors()
    assert any(tuple(e["loc"]) == where and words in e["msg"] for e in errors), errors

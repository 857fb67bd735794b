"""The hopper's obstacles: a box it hits hopping on at its table's numbers (a failed run naming the collision)
it leaps with the sensor trigger and goes on to the target; two boxes of other heights and places in one run;
boxes it cannot leap refused naming the field. Clearances are measured on the simulated figure's shapes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.control.graph.locomotion import run_legged
from physanim.control.graph.obstacles import Obstacle, lowest_over, segment_box_distance
from physanim.control.graph.skills import shipped_table
from physanim.tasks import locomotion

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def hopper(**fields: object) -> locomotion.LocomotionSpec:
    return locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "creature": "hopper", **fields})


def test_without_the_trigger_it_hits_the_box_and_with_it_clears_it_and_arrives() -> None:
    spec = tasks.parse_spec(json.loads((EXAMPLES / "locomotion_hopper_obstacle.json").read_text()))
    box = spec.obstacles[0]
    blind = run_legged(spec, shipped_table("hopper"), leap=False)
    assert blind.solver.status == "failed"
    said = blind.solver.return_status
    assert " hit obstacle 1 " in said and "at t = " in said and "at x = " in said, said
    x_hit = float(said.split("at x = ")[1].split(" m")[0])
    assert box.near - 0.05 <= x_hit <= box.far + 0.05
    assert blind.validity["obstacle_1_clearance_m"] < 0 and blind.validity["arrived"] == 0.0

    motion = locomotion.solve(spec).motion
    v = motion.validity
    assert motion.solver.status == "succeeded", motion.solver.return_status
    assert v["obstacle_1_clearance_m"] > 0.0 and v["leaps"] >= 1 and v["hops"] > 10
    assert v["arrived"] == 1.0 and v["final_distance_to_target_m"] < spec.seek.arrive_radius
    assert "obstacle_1" in motion.bodies and any(b.name == "obstacle_1" for b in motion.model.bodies)


def test_two_boxes_of_other_heights_and_places_are_both_cleared() -> None:
    boxes = [{"x": 3.5, "width": 0.3, "height": 0.12}, {"x": 6.0, "width": 0.2, "height": 0.08}]
    spec = hopper(duration=30, seek={"target": 9.0, "velocity": 1.0, "arrive_radius": 0.3, "hold": 3.0},
                  obstacles=boxes)
    blind = run_legged(spec, shipped_table("hopper"), leap=False)
    assert blind.solver.status == "failed" and "hit obstacle" in blind.solver.return_status
    motion = locomotion.solve(spec).motion
    v = motion.validity
    assert motion.solver.status == "succeeded", motion.solver.return_status
    assert v["obstacle_1_clearance_m"] > 0.0 and v["obstacle_2_clearance_m"] > 0.0
    assert v["arrived"] == 1.0


# boxes of other sizes and places, each hit without the trigger, hopping on at 1 m/s
@pytest.mark.parametrize("box", [{"x": 3.0, "width": 0.15, "height": 0.12}, {"x": 4.5, "width": 0.2, "height": 0.15},
                                 {"x": 5.5, "width": 0.1, "height": 0.2}])
def test_a_box_it_hits_hopping_on_is_leapt(box: dict) -> None:
    spec = hopper(duration=9, script=[{"command": "move_forward", "velocity": 1.0, "duration": 9}], obstacles=[box])
    blind = run_legged(spec, shipped_table("hopper"), leap=False)
    assert blind.solver.status == "failed" and "hit obstacle 1" in blind.solver.return_status
    motion = locomotion.solve(spec).motion
    assert motion.solver.status == "succeeded", motion.solver.return_status
    assert motion.validity["obstacle_1_clearance_m"] > 0.0 and motion.validity["leaps"] >= 1
    assert motion.coordinates["base_x"][-1] > box["x"] + 2.0  # and hops on past it


@pytest.mark.parametrize(("box", "where", "words"), [
    ({"x": 0.1, "width": 0.3, "height": 0.1}, ("obstacles", 0, "x"), "over the hopper's start"),
    ({"x": 3.0, "width": 0.3, "height": 0.6}, ("obstacles", 0, "height"), "too tall for the hopper"),
    ({"x": 5.0, "width": 0.3, "height": 0.1}, ("obstacles", 0, "x"), "cannot stop on it"),
])
def test_boxes_it_cannot_leap_are_refused_naming_the_field(box: dict, where: tuple, words: str) -> None:
    with pytest.raises(ValidationError) as raised:
        hopper(seek={"target": 5.0}, obstacles=[box])
    errors = raised.value.errors()
    assert any(words in e["msg"] for e in errors), errors
    assert any(".".join(map(str, where)) in e["msg"] for e in errors), errors


def test_the_biped_is_refused_obstacles() -> None:
    with pytest.raises(ValidationError, match="only the hopper leaps"):
        locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "creature": "biped", "seek": {"target": 3.0},
                                                  "obstacles": [{"x": 2.0, "height": 0.1}]})


def test_the_box_check_sees_a_thin_edge_through_it_and_a_capsule_beside_it() -> None:
    box = Obstacle(x=1.0, width=0.2, height=0.1)
    a, b = np.array([[0.5, 0.05], [0.5, 0.3], [1.15, 0.0]]), np.array([[1.5, 0.05], [1.5, 0.3], [1.15, 0.5]])
    d = segment_box_distance(a, b, box)
    assert d[0] == 0.0  # an edge straight through it
    assert d[1] == pytest.approx(0.2)  # a level segment 0.2 above its top
    assert d[2] == pytest.approx(0.05)  # upright 5 cm beside its far side
    low = lowest_over(a, b, np.array([0.0, 0.02, 0.06]), box)
    assert low[0] == pytest.approx(0.05) and low[1] == pytest.approx(0.28) and np.isinf(low[2])

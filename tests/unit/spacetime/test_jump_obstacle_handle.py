"""The jump's obstacle is a handle in the scene (issue 18): its top centre, bound to the box's x and
height, so dragging it moves the box along the floor or raises it, and the edit re-solves warm."""

from physanim import tasks

SPEC = {"kind": "jump", "model": "luxo", "target": {"x": 0.5}, "obstacle": {"height": 0.04},
        "durations": {"takeoff": 0.4, "flight": 0.35, "landing": 0.4}}  # a given flight: the height is a value


def test_the_obstacle_handle_sets_its_x_and_height_and_the_edit_resolves_warm() -> None:
    first = tasks.solve(tasks.parse_spec(SPEC))
    handles = {h.name: h for h in first.motion.handles}
    assert handles["target"].bind == {"x": "target.x"}
    obstacle = handles["obstacle"]
    assert obstacle.bind == {"x": "obstacle.x", "y": "obstacle.height"}
    assert obstacle.position == [0.25, 0.04, 0.0]  # half-way by default, at the box's top
    assert first.motion.solver.status == "succeeded"

    # what a drag of the handle's Y arrow commits: the bound field set to the marker's new height
    raised = tasks.parse_spec({**SPEC, "obstacle": {"height": 0.07, "x": 0.25}})
    second = tasks.solve(raised, warm_start=first.warm_start)
    assert second.motion.solver.status == "succeeded" and second.motion.solver_state["warm_started"]
    assert not second.motion.violated_constraints
    assert {h.name: h.position for h in second.motion.handles}["obstacle"] == [0.25, 0.07, 0.0]

"""The spacetime constraints panel in Chromium, with the mouse: a pose constraint added at the playhead
and posed with its slider moves the re-solved figure's pose there to it; a constraint removed no longer
binds; undo brings back the earlier spec and its motion; a point target placed by clicking the figure and
an obstacle by clicking the floor; an infeasible result's missed constraint in red with the server's words."""

import math

import numpy as np
import pytest
from playwright.sync_api import Page, expect
from studio_page import click_slider_at, solve_in_page, state, unexpected, wait_for_new_motion

# Small: 20 steps of a 1 m pendulum swung up in 2 s (a knot every 0.1 s).
SWING_UP = {"kind": "spacetime", "model": "pendulum", "phases": [{"name": "swing", "steps": 20, "duration": 2.0}],
            "constraints": [
                {"type": "pose", "name": "hanging", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                {"type": "pose", "name": "up", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0.0}}]}
T = 1.0
ROWS = "#constraints .constraint-row"
RACE = ("409",)  # a superseded job that had just finished answers its cancel with 409


def at(motion: dict, name: str, t: float) -> float:
    return float(np.interp(t, motion["times"], motion["coordinates"][name]))


def test_add_pose_then_remove_and_undo(page: Page, physanim_server, console_errors, artifacts):
    first, motion = solve_in_page(page, SWING_UP)
    rows = page.locator(ROWS)
    expect(rows).to_have_count(2)
    expect(rows.nth(0)).to_contain_text("hanging")
    expect(rows.nth(1)).to_contain_text("t = 2.000 s")
    expect(rows.nth(1).locator(".c-state")).to_have_text("met")

    # A pose at the playhead: the figure's pose there, one command, solved again.
    page.evaluate(f"physanim.seek({T + 0.02})")  # between knots: the constraint goes to the nearest, 1.0 s
    page.get_by_role("button", name="+ pose").click()
    spec = state(page, "spec")
    added = spec["constraints"][2]
    assert added == {"type": "pose", "name": "pose @ 1.000", "at": T, "q": {"hinge": added["q"]["hinge"]}}
    assert added["q"]["hinge"] == pytest.approx(at(motion, "hinge", T), abs=1e-3)
    second = wait_for_new_motion(page, first["id"])
    assert second["status"] == "succeeded", second
    assert second["spec"]["warm_start"] == first["id"]  # sent warm (a new structure: the server solves it cold)
    expect(rows).to_have_count(3)
    expect(rows.nth(2)).to_have_class("constraint-row selected")

    # Its sliders are the pose panel's: drag the hinge 1 rad down, release, and the solve follows.
    expect(page.locator("#poses .pose-select")).to_have_value("2")
    slider = page.locator("#poses input[data-coord=hinge]")
    target = added["q"]["hinge"] - 1.0
    click_slider_at(page, slider, target)
    posed = state(page, "spec.constraints[2].q.hinge")
    assert posed == pytest.approx(target, abs=0.05)
    third = wait_for_new_motion(page, second["id"])
    assert third["status"] == "succeeded", third
    new = state(page, "motion")
    assert at(new, "hinge", T) == pytest.approx(posed, abs=1e-4)
    assert abs(at(new, "hinge", T) - at(motion, "hinge", T)) > 0.9
    # ... and the figure in the scene stands in that pose at T: the bob 1 m from the hinge at that angle.
    page.evaluate(f"physanim.seek({T})")
    bob = page.evaluate("physanim.bodyPosition('bob')")
    assert bob == pytest.approx([math.sin(posed), -math.cos(posed), 0.0], abs=2e-3)
    expect(rows.nth(1).locator(".c-state")).to_have_text("met")
    page.wait_for_timeout(150)
    page.locator(".app").screenshot(path=str(artifacts / "constraints_panel.png"))

    # Remove "up" with its ×: the end is free now, and the re-solved swing no longer ends upright.
    page.get_by_role("button", name="remove up").click()
    assert [c.get("name") for c in state(page, "spec.constraints")] == ["hanging", "pose @ 1.000"]
    fourth = wait_for_new_motion(page, third["id"])
    freed = state(page, "motion")
    assert abs(at(freed, "hinge", 2.0) - math.pi) > 0.3
    assert at(new, "hinge", 2.0) == pytest.approx(3.14159, abs=1e-4)
    assert at(freed, "hinge", T) == pytest.approx(posed, abs=1e-4)  # the pose still binds
    expect(rows).to_have_count(2)

    # Undo: the earlier spec, and its motion (the job that answered it, reopened).
    page.locator("body").click(position={"x": 5, "y": 5})
    page.keyboard.press("Control+z")
    assert [c.get("name") for c in state(page, "spec.constraints")] == ["hanging", "up", "pose @ 1.000"]
    page.wait_for_function("(id) => physanim.state.motionJobId === id", arg=third["id"])
    assert at(state(page, "motion"), "hinge", 2.0) == pytest.approx(3.14159, abs=1e-4)
    expect(rows).to_have_count(3)
    assert fourth["id"] != third["id"]
    assert unexpected(console_errors, allowed=RACE) == []


def test_point_target_by_clicking_the_figure_and_a_missed_constraint_in_red(page: Page, physanim_server,
                                                                            console_errors, artifacts):
    # Unreachable: the end pose elastic and the motor at a tenth of what holding the bob out takes.
    spec = {**SWING_UP, "constraints": [SWING_UP["constraints"][0], {**SWING_UP["constraints"][1], "elastic": True},
                                        {"type": "torque_limits", "limits": {"hinge_motor": [-1.0, 1.0]}}]}
    first, motion = solve_in_page(page, spec, status="infeasible")
    up = page.locator(ROWS).nth(1)
    expect(up).to_have_class("constraint-row c-violated")
    expect(up.locator(".c-state")).to_contain_text("missed: up")
    expect(page.locator("#constraints .constraint-verdict")).to_contain_text("Not every constraint could be met")
    assert "rgb(255, 77, 79)" in up.locator(".c-name").evaluate("e => getComputedStyle(e).color")

    # A point target: click the bob at the playhead; the point under the pointer held where it is.
    page.evaluate(f"physanim.seek({T})")
    page.get_by_role("button", name="+ point target").click()
    expect(page.locator("#constraints .constraint-pick")).to_contain_text("Click a body")
    bob = page.evaluate("physanim.bodyPosition('bob')")
    p = page.evaluate("(xyz) => physanim.project(xyz)", bob)
    page.mouse.click(p["x"], p["y"])
    target = state(page, "spec.constraints[3]")
    assert target["type"] == "point" and target["body"] == "bob" and target["at"] == T
    assert sorted(target["position"]) == ["x", "y"]  # a planar figure's point never leaves z = const
    offset = np.array(target["point"])
    assert np.linalg.norm(offset) < 0.07  # on the bob (a 6 cm sphere)
    world = np.array(bob) + offset  # the bob's frame is the world's turned about z; near enough at this size
    assert [target["position"]["x"], target["position"]["y"]] == pytest.approx(world[:2].tolist(), abs=0.07)
    second = wait_for_new_motion(page, first["id"])
    assert "bob @ 1.000_3" in page.evaluate("physanim.handlePositions()")  # the server's handle for it
    page.wait_for_timeout(150)
    page.locator(".app").screenshot(path=str(artifacts / "constraints_panel_missed.png"))

    # An obstacle: click the floor (as drawn, under the hanging bob) half a metre out; a box stands there.
    page.get_by_role("button", name="+ obstacle").click()
    floor = page.evaluate("physanim.viewport.scene.getObjectByName('ground').position.y")
    p = page.evaluate("(xyz) => physanim.project(xyz)", [0.5, floor, 0.0])
    page.mouse.click(p["x"], p["y"])
    box = state(page, "spec.constraints[4]")
    assert box["type"] == "obstacle" and box["height"] == 0.1
    assert (box["x_min"] + box["x_max"]) / 2 == pytest.approx(0.5, abs=0.01)
    assert box["x_max"] - box["x_min"] == pytest.approx(0.2)
    drawn = page.evaluate("(() => { const b = physanim.viewport.scene.getObjectByName('obstacle_4');"
                          " return b && [b.position.x, b.geometry.parameters.width]; })()")
    assert drawn == pytest.approx([0.5, 0.2], abs=0.01)
    expect(page.locator(ROWS)).to_have_count(5)
    third = wait_for_new_motion(page, second["id"])
    sent = third["spec"]["constraints"][4]  # as the server took it (its defaults written out)
    assert {k: sent[k] for k in box} == box and sent["points"] == []  # the pendulum has no contact points
    assert unexpected(console_errors, allowed=RACE) == []

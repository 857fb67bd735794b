"""The curve editor on the plot panel, in Chromium with the mouse: the series over time a spec's schema declares
(`x-series`: a simulate's controls, a tracking figure's joint keyframes, an inverse's trajectory, a hybrid's given
motion) shown as points; a point dragged in time
and value, one added by a double-click, one deleted by a right-click and one by Delete, each one command that
re-runs the task; the new motion follows the edit there; undo restores the spec and the motion."""

import numpy as np
import pytest
from playwright.sync_api import Page, expect
from studio_page import solve_in_page, state, unexpected, wait_for_new_motion

POINTS = "[data-plot=curves] .curve-point"
# A job superseded by the next edit is cancelled: if it has just finished, the server answers the cancel with 409.
RACE = ("409",)

SIMULATE = {"kind": "simulate", "model": "pendulum", "duration": 1.0, "dt": 0.002, "contact": False,
            "controls": {"times": [0.0, 0.5, 1.0], "values": {"hinge_motor": [0.0, 2.0, 0.0]}}}
TRACKING = {"kind": "tracking", "duration": 1.0, "dt": 0.002, "objects": [
    {"type": "figure", "name": "arm", "model": "pendulum", "gains": {"kp": 400, "kd": 40},
     "joints": {"hinge": {"interpolation": "linear", "keyframes": [
         {"time": 0.0, "value": [0.0]}, {"time": 0.5, "value": [0.8]}, {"time": 1.0, "value": [0.8]}]}}}]}

INVERSE = {"kind": "inverse", "model": "pendulum", "differentiation": "spline", "contact": False,
           "trajectory": {"times": [0.0, 0.25, 0.5, 0.75, 1.0], "values": {"hinge": [0.0, 0.3, 0.6, 0.3, 0.0]}}}
HYBRID = {"kind": "hybrid", "model": "double_pendulum", "contact": False, "dt": 0.001, "q0": {"elbow": 0.3},
          "times": [0.0, 0.5, 1.0, 1.5, 2.0], "motion": {"shoulder": [0.0, 0.4, 0.0, -0.4, 0.0]}}


def at(motion: dict, group: str, name: str, t: float) -> float:
    values = motion[group][name]
    return float(np.interp(t, motion["times"][:len(values)], values))


def screen(page: Page, t: float, v: float) -> tuple[float, float]:
    """The page point of (time, value) on the curve editor's plot."""
    p = page.evaluate("""([t, v]) => { const u = physanim.plots.curves.chart; const r = u.over.getBoundingClientRect();
        return [r.left + u.valToPos(t, 'x'), r.top + u.valToPos(v, 'y')]; }""", [t, v])
    return p[0], p[1]


def drawn(page: Page) -> list[list[float]]:
    """(time, value) of each point as drawn, read back through the plot's scales."""
    return page.evaluate("""(sel) => { const u = physanim.plots.curves.chart;
        return [...document.querySelectorAll(sel)].map((c) => [u.posToVal(+c.getAttribute('cx'), 'x'),
                                                              u.posToVal(+c.getAttribute('cy'), 'y')]); }""", POINTS)


def drag_point(page: Page, index: int, to: tuple[float, float]) -> None:
    """As a person drags a point: press on it, move in steps to (time, value), release."""
    box = page.locator(POINTS).nth(index).bounding_box()
    x0, y0 = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    x1, y1 = screen(page, *to)
    page.mouse.move(x0, y0)
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(x0 + (x1 - x0) * k / 10, y0 + (y1 - y0) * k / 10)
    page.mouse.up()


def open_curve(page: Page, spec: dict, ready: str, key: str, points: int) -> tuple[dict, dict]:
    """Solve `spec` in the page, still the figure, and see the curve editor on the series `key` with its points."""
    first, motion = solve_in_page(page, spec, ready)
    page.evaluate("physanim.pause()")
    expect(page.get_by_label("curve to edit")).to_have_value(key)
    expect(page.locator(POINTS)).to_have_count(points)
    return first, motion


def undo(page: Page, previous: str) -> dict:
    page.keyboard.press("Control+z")
    return wait_for_new_motion(page, previous)


def test_simulate_controls_dragged_added_and_deleted_on_the_plot(page: Page, physanim_server, console_errors,
                                                                 artifacts):
    first, motion = open_curve(page, SIMULATE, "s.motion.forces?.hinge_motor", "controls|hinge_motor|0", 3)
    expect(page.locator("[data-plot=curves] .u-legend")).to_contain_text("result: hinge_motor")
    for (t, v), (dt_, dv) in zip([(0, 0), (0.5, 2), (1, 0)], drawn(page), strict=True):
        assert dt_ == pytest.approx(t, abs=0.01) and dv == pytest.approx(v, abs=0.03)

    # Drag the middle point later and higher: one command; the task re-runs on release.
    drag_point(page, 1, (0.7, 2.4))
    second = wait_for_new_motion(page, first["id"])
    controls = state(page, "spec.controls")
    assert len(controls["times"]) == 3
    t1, v1 = controls["times"][1], controls["values"]["hinge_motor"][1]
    assert t1 == pytest.approx(0.7, abs=0.02) and v1 == pytest.approx(2.4, abs=0.1)
    assert second["spec"]["controls"] == controls
    new = state(page, "motion")
    # the applied torque follows the moved sample there (the pendulum's gear is 1), the swing changes after
    assert at(new, "forces", "hinge_motor", t1) == pytest.approx(v1, abs=0.02)
    assert at(motion, "forces", "hinge_motor", t1) < 1.5
    assert abs(at(new, "forces", "hinge_motor", 0.5) - 2.0) > 0.2  # and no longer has 2 N m at 0.5 s
    assert abs(at(new, "coordinates", "hinge", 1.0) - at(motion, "coordinates", "hinge", 1.0)) > 0.02
    page.wait_for_timeout(150)
    page.locator(".app").screenshot(path=str(artifacts / "curve_editor.png"))

    # Double-click on the plot adds a point there.
    page.mouse.dblclick(*screen(page, 0.25, -1.0))
    third = wait_for_new_motion(page, second["id"])
    controls = state(page, "spec.controls")
    assert len(controls["times"]) == 4
    assert controls["times"][1] == pytest.approx(0.25, abs=0.02)
    assert controls["values"]["hinge_motor"][1] == pytest.approx(-1.0, abs=0.1)
    assert at(state(page, "motion"), "forces", "hinge_motor", controls["times"][1]) == pytest.approx(
        controls["values"]["hinge_motor"][1], abs=0.02)
    expect(page.locator(POINTS)).to_have_count(4)

    # A right-click on it deletes it: the spec the drag made, whose job answers it again.
    page.locator(POINTS).nth(1).click(button="right")
    fourth = wait_for_new_motion(page, third["id"])
    assert state(page, "spec.controls") == second["spec"]["controls"]
    assert fourth["id"] == second["id"]

    # Select the last point with a click, delete it with the Delete key.
    page.locator(POINTS).nth(2).click()
    expect(page.locator(POINTS).nth(2)).to_have_class("curve-point selected")
    page.keyboard.press("Delete")
    fifth = wait_for_new_motion(page, fourth["id"])
    assert state(page, "spec.controls.times") == [0.0, t1]
    expect(page.locator(POINTS)).to_have_count(2)

    # Undo, edit by edit, back to the first spec and its motion.
    sixth = undo(page, fifth["id"])
    assert state(page, "spec.controls") == second["spec"]["controls"] and sixth["id"] == second["id"]
    seventh = undo(page, sixth["id"])
    assert len(state(page, "spec.controls.times")) == 4 and seventh["id"] == third["id"]
    eighth = undo(page, seventh["id"])
    assert eighth["id"] == second["id"]
    ninth = undo(page, eighth["id"])
    assert state(page, "spec") == {**state(page, "spec"), **SIMULATE} and ninth["id"] == first["id"]
    assert state(page, "motion.forces.hinge_motor") == motion["forces"]["hinge_motor"]
    for (t, v), (dt_, dv) in zip([(0, 0), (0.5, 2), (1, 0)], drawn(page), strict=True):
        assert dt_ == pytest.approx(t, abs=0.01) and dv == pytest.approx(v, abs=0.03)
    assert unexpected(console_errors, allowed=RACE) == []


def test_a_tracking_joint_keyframe_dragged_moves_the_tracked_joint_there(page: Page, physanim_server,
                                                                         console_errors, artifacts):
    first, motion = open_curve(page, TRACKING, "s.motion.coordinates?.['arm.hinge']", "objects.0.joints|hinge|0", 3)
    assert at(motion, "coordinates", "arm.hinge", 0.5) == pytest.approx(0.8, abs=0.05)

    drag_point(page, 1, (0.5, 0.2))
    second = wait_for_new_motion(page, first["id"])
    keyframes = state(page, "spec.objects[0].joints.hinge.keyframes")
    t1, v1 = keyframes[1]["time"], keyframes[1]["value"][0]
    assert t1 == pytest.approx(0.5, abs=0.02) and v1 == pytest.approx(0.2, abs=0.05)
    new = state(page, "motion")
    assert at(new, "coordinates", "arm.hinge", t1) == pytest.approx(v1, abs=0.05)  # the joint follows it there
    assert at(new, "coordinates", "arm.hinge", t1) < at(motion, "coordinates", "arm.hinge", t1) - 0.4
    page.wait_for_timeout(150)
    page.locator("#plots").screenshot(path=str(artifacts / "curve_editor_tracking.png"))

    # Undo: the keyframes as they were, and the motion of the first job.
    undone = undo(page, second["id"])
    assert undone["id"] == first["id"]
    given = TRACKING["objects"][0]["joints"]["hinge"]["keyframes"]
    assert state(page, "spec.objects[0].joints.hinge.keyframes") == given
    assert state(page, "motion.coordinates")["arm.hinge"] == motion["coordinates"]["arm.hinge"]
    assert unexpected(console_errors, allowed=RACE) == []


def test_an_inverse_trajectory_sample_dragged_changes_the_motion_and_its_torques_there(page: Page, physanim_server,
                                                                                      console_errors, artifacts):
    first, motion = open_curve(page, INVERSE, "s.motion.coordinates?.hinge", "trajectory|hinge|0", 5)
    (torque,) = motion["forces"]  # the pendulum's one actuator

    drag_point(page, 2, (0.5, 0.8))  # the middle sample higher (inside the plot): the swing goes further out
    second = wait_for_new_motion(page, first["id"])
    trajectory = state(page, "spec.trajectory")
    t2, v2 = trajectory["times"][2], trajectory["values"]["hinge"][2]
    assert t2 == pytest.approx(0.5, abs=0.02) and v2 == pytest.approx(0.8, abs=0.05)
    assert second["spec"]["trajectory"] == trajectory
    new = state(page, "motion")
    assert at(new, "coordinates", "hinge", t2) == pytest.approx(v2, abs=1e-3)  # the motion is the one given
    # inverse dynamics: the torque that holds the pendulum further out (gravity's moment grows with sin q) differs
    assert abs(at(new, "forces", torque, t2) - at(motion, "forces", torque, t2)) > 0.1
    page.wait_for_timeout(150)
    page.locator("#plots").screenshot(path=str(artifacts / "curve_editor_inverse.png"))

    undone = undo(page, second["id"])
    assert undone["id"] == first["id"] and state(page, "spec.trajectory") == INVERSE["trajectory"]
    assert state(page, "motion.forces")[torque] == motion["forces"][torque]
    assert unexpected(console_errors, allowed=RACE) == []


def test_a_hybrid_given_motion_sample_dragged_moves_that_joint_and_the_free_one_answers(page: Page, physanim_server,
                                                                                       console_errors, artifacts):
    first, motion = open_curve(page, HYBRID, "s.motion.coordinates?.elbow", "motion|shoulder|0", 5)
    assert at(motion, "coordinates", "shoulder", 0.5) == pytest.approx(0.4, abs=0.01)

    drag_point(page, 1, (0.5, 0.8))
    second = wait_for_new_motion(page, first["id"])
    spec = state(page, "spec")
    t1, v1 = spec["times"][1], spec["motion"]["shoulder"][1]
    assert t1 == pytest.approx(0.5, abs=0.02) and v1 == pytest.approx(0.8, abs=0.05)
    new = state(page, "motion")
    assert at(new, "coordinates", "shoulder", t1) == pytest.approx(v1, abs=0.01)  # the given joint goes there
    # the free elbow is driven by the shoulder's motion: a larger swing moves it otherwise from then on
    late = [t for t in new["times"] if t > t1]
    assert max(abs(at(new, "coordinates", "elbow", t) - at(motion, "coordinates", "elbow", t)) for t in late) > 0.05
    page.wait_for_timeout(150)
    page.locator("#plots").screenshot(path=str(artifacts / "curve_editor_hybrid.png"))

    undone = undo(page, second["id"])
    assert undone["id"] == first["id"] and state(page, "spec.motion") == HYBRID["motion"]
    assert state(page, "motion.coordinates")["elbow"] == motion["coordinates"]["elbow"]
    assert unexpected(console_errors, allowed=RACE) == []

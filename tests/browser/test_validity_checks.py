"""Results a newcomer can read: each validity figure with the server's unit, limit and colour, a succeeded
motion that fails a check says so in red (in the Results tab and the status strip), and an infeasible
result's violated constraints are red ticks on the timeline that seek to their time, and a missed target is
red in the scene, its label saying what it missed."""

import json

from playwright.sync_api import Page, expect
from studio_page import side_tab, solve_in_page, state, unexpected, wait_for_new_motion

PARTICLE = {"kind": "particle", "mass": 1.0, "start": 0.0, "end": 2.0, "duration": 1.5, "steps": 200,
            "rest_at_ends": True, "gravity": 0.0, "solver": "seed-sqp"}
# Contradictory: from rest at 0 to 2 m at rest, through -1 m at rest half-way, with at most 2 N: IPOPT
# ends infeasible, the pose at 0.5 s and the end missed (0.1 s of solving).
INFEASIBLE = {
    "kind": "spacetime",
    "model": {"name": "particle", "planar": True,
              "bodies": [{"name": "particle", "joint": {"name": "x", "type": "prismatic", "axis": [1, 0, 0]},
                          "mass": 1.0, "geometry": [{"type": "sphere", "size": [0.05], "color": "#f0a040"}]}],
              "actuators": [{"name": "f", "joint": "x"}]},
    "phases": [{"name": "move", "steps": 30, "duration": 1.0}],
    "constraints": [{"type": "pose", "name": "A", "at": "start", "q": {"x": 0.0}, "v": {"x": 0.0}},
                    {"type": "pose", "name": "B", "at": "end", "q": {"x": 2.0}, "v": {"x": 0.0}},
                    {"type": "torque_limits", "name": "weak", "limits": {"f": [-2.0, 2.0]}},
                    {"type": "pose", "name": "C", "at": 0.5, "q": {"x": -1.0}, "v": {"x": 0.0}}],
    "objectives": [{"type": "torque_squared"}], "transcription": "finite_differences", "solver": "ipopt",
}
RED = "rgb(244, 124, 124)"  # style.css --bad


def test_a_failing_check_is_red_and_said_and_passing_ones_are_not(page: Page, physanim_server, console_errors,
                                                                 artifacts) -> None:
    # 10 samples: the forces found, replayed on a finer step, miss B by 3.6 cm (limit 1 cm); still succeeded
    solve_in_page(page, {**PARTICLE, "steps": 10}, "true")
    side_tab(page, "Results")
    row = page.locator("#results tr.check-fail[data-figure=resimulated_end_error_m]")
    expect(row).to_be_visible()
    expect(row).to_contain_text("resimulated end error")
    expect(row).to_contain_text("0.036 m")
    expect(row).to_contain_text("≤ 0.01 m")
    assert row.locator("td").evaluate("e => getComputedStyle(e).color") == RED
    expect(page.locator("#results tr.check-pass[data-figure=dynamics_residual_N]")).to_contain_text("≤ 1.00e-6 N")
    words = "but 1 check failed: resimulated end error 0.036 m is over its 0.01 m limit."
    verdict = page.locator("#results .verdict")
    expect(verdict).to_contain_text(words)
    assert verdict.evaluate("e => getComputedStyle(e).color") == RED
    status = page.locator("#jobs .status-text")
    expect(status).to_contain_text(words)
    assert status.evaluate("e => e.classList.contains('check-fail')")
    page.screenshot(path=str(artifacts / "validity-check-failed.png"))

    # 200 samples: every check passes, nothing is red and the verdict says nothing of checks
    job = state(page, "job")
    side_tab(page, "Task")
    page.get_by_role("tab", name="JSON").click()
    page.locator(".spec-text").fill(json.dumps(PARTICLE))
    page.get_by_role("button", name="Solve", exact=True).click()
    wait_for_new_motion(page, job["id"])
    side_tab(page, "Results")
    expect(page.locator("#results tr.check-pass")).to_have_count(2)
    expect(page.locator("#results tr.check-fail")).to_have_count(0)
    expect(verdict).not_to_contain_text("check")
    assert verdict.evaluate("e => getComputedStyle(e).color") != RED
    assert not status.evaluate("e => e.classList.contains('check-fail')")
    assert unexpected(console_errors) == []


def test_violated_constraints_are_ticks_on_the_timeline_that_seek(page: Page, physanim_server, console_errors,
                                                                  artifacts) -> None:
    _, motion = solve_in_page(page, INFEASIBLE, status="infeasible")
    violated = {v["name"]: v["time"] for v in motion["violated_constraints"]}
    assert set(violated) == {"B x", "C x"}, violated

    ticks = page.locator("#timeline .mark-track .time-mark.violation")
    expect(ticks).to_have_count(2)
    mid = page.locator("#timeline .time-mark.violation[title*='C x']")
    assert "violated at t = 0.500 s" in mid.get_attribute("title")
    assert mid.evaluate("e => getComputedStyle(e, '::after').backgroundColor") == "rgb(255, 77, 79)"
    assert page.locator("#plots .plot-marks .violation-line").count() >= 2  # drawn over the plots too
    page.evaluate("physanim.seek(0)")
    mid.click()
    assert abs(state(page, "time") - violated["C x"]) < 1e-9
    page.locator("#timeline .time-mark.violation[title*='B x']").click()
    assert abs(state(page, "time") - violated["B x"]) < 1e-9
    # each missed pose is a ghost of the figure in the pose asked, in the scene
    assert {g["name"] for g in motion["ghosts"]} == {"missed_B", "missed_C"}
    page.evaluate("physanim.seek(0.5)")
    drawn = page.evaluate("""() => { const g = physanim.viewport.scene.getObjectByName('ghost:missed_C');
        if (!g) return null; let x = null; g.traverse(o => { if (o.isMesh && x === null)
        x = o.parent.getWorldPosition(new o.position.constructor()).x; }); return { visible: g.visible, x }; }""")
    assert drawn is not None and drawn["visible"] and abs(drawn["x"] - -1.0) < 1e-6, drawn
    page.screenshot(path=str(artifacts / "violated-constraint-ticks.png"))
    assert unexpected(console_errors) == []


# The pendulum cannot lift its tip to the top with 2 % of its torque: the point constraint is elastic, so the
# solve ends infeasible with that constraint missed at the end (30 steps, a fraction of a second).
MISSED_POINT = {
    "kind": "spacetime", "model": "pendulum", "phases": [{"name": "swing", "duration": 1.0, "steps": 30}],
    "constraints": [{"type": "pose", "name": "hanging", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                    {"type": "point", "name": "tip_up", "body": "rod", "point": [0, -1.0, 0], "at": "end",
                     "position": {"x": 0.0, "y": 1.0}, "elastic": True},
                    {"type": "torque_limits", "scale": 0.02}],
    "objectives": [{"type": "torque_squared"}],
}


def test_a_missed_target_is_red_in_the_scene_with_what_it_missed(page: Page, physanim_server, console_errors,
                                                                  artifacts) -> None:
    _, motion = solve_in_page(page, MISSED_POINT, status="infeasible")
    violated = motion["violated_constraints"]
    assert [v["name"] for v in violated] == ["tip_up y"] and violated[0]["time"] == 1.0, violated
    missed = page.evaluate("physanim.handlesMissed()")
    (name, words), = missed.items()
    assert name.startswith("tip_up") and words.startswith("missed: tip_up y by ") and "t = 1.000 s" in words
    label = page.locator(".handle-label.violated")
    expect(label).to_have_count(1)
    expect(label).to_contain_text("missed: tip_up y")
    assert label.evaluate("e => getComputedStyle(e).backgroundColor") == "rgb(255, 77, 79)"  # VIOLATION_COLOR
    page.screenshot(path=str(artifacts / "missed-target-in-scene.png"))
    assert unexpected(console_errors) == []

"""A person's path through the studio with the Luxo jump (`"kind": "jump"`), in real Chromium
against a live server: pick the kind, set the target in the form, solve and see progress, play,
drag the target marker with the mouse, see a warm-started re-solve land at the new target, undo,
lengthen the take-off on the phase strip, lower the torque scale with its slider over the scene,
export glTF and read it back. Skipped while the server does not offer the jump kind."""

import json

import pytest
from playwright.sync_api import Page, expect
from studio_page import (
    click_slider_at,
    drag_arrow,
    get_json,
    gltf_animation,
    side_tab,
    state,
    unexpected,
    wait_for_new_motion,
)

SOLVE_MS = 180_000  # a cold jump on a busy 2-core machine


@pytest.fixture
def jump_kind(physanim_server) -> dict:
    kinds = {t["kind"]: t for t in get_json(f"{physanim_server.url}/api/tasks")}
    if "jump" not in kinds:
        pytest.skip("the server has no `jump` task kind yet (GET /api/tasks lists: " + ", ".join(kinds) + ")")
    return kinds["jump"]


def landing_x(motion: dict) -> float:
    """Where the lamp ends: its base's x at the last sample."""
    return motion["bodies"]["base"]["position"][-1][0]


def test_jump_path_solve_drag_target_warm_resolve_undo_export(page: Page, physanim_server, jump_kind, console_errors,
                                                             artifacts):
    schema = jump_kind["spec_schema"]
    page.goto("/?autosolve=0")
    page.get_by_label("task kind").select_option("jump")
    expect(page.locator("[data-field='target.x']")).to_be_visible()
    # Picking the kind solved nothing; set the target and press Solve (later edits re-solve by themselves).
    target = page.locator("[data-field='target.x'] input")
    target.fill("0.4")
    target.press("Enter")
    page.get_by_role("button", name="Solve", exact=True).click()
    page.wait_for_function("""() => { const s = physanim.state;
        return s.lastSubmittedSpec?.target?.x === 0.4 && s.jobId && s.motionJobId === s.jobId; }""", timeout=SOLVE_MS)
    job = state(page, "job")
    assert job["status"] == "succeeded", job
    assert page.evaluate("physanim.state.job.progress.iteration") > 1
    expect(page.locator(".progress-chart canvas")).to_have_count(1)
    motion = state(page, "motion")
    handle = next(h for h in motion["handles"] if "target.x" in h["bind"].values())
    assert abs(handle["position"][0] - 0.4) < 1e-6
    page.evaluate(f"physanim.seek({motion['times'][-1] * 0.4})")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "jump-solved.png"))

    # Drag the target's X arrow with the mouse; on release a warm-started job lands further on.
    page.evaluate(f"physanim.selectHandle({json.dumps(handle['name'])})")
    page.evaluate("physanim.seek(0)")
    drag_arrow(page, "X", moves=10, step_px=5)
    moved = wait_for_new_motion(page, job["id"], timeout=SOLVE_MS)
    sent = state(page, "lastSubmittedSpec")
    assert sent["target"]["x"] > 0.4 + 0.02
    if "warm_start" in schema.get("properties", {}):
        assert sent["warm_start"] == job["id"]
    assert moved["status"] == "succeeded", moved
    new_motion = state(page, "motion")
    new_handle = next(h for h in new_motion["handles"] if h["name"] == handle["name"])
    assert abs(new_handle["position"][0] - sent["target"]["x"]) < 1e-6
    assert landing_x(new_motion) > landing_x(motion) + 0.01  # the new motion differs and ends further on

    page.mouse.click(5, 5)
    page.keyboard.press("Control+z")
    undone = wait_for_new_motion(page, moved["id"], timeout=SOLVE_MS)
    assert state(page, "lastSubmittedSpec")["target"]["x"] == 0.4

    # Contact forces as arrows at the contact points during the take-off stance.
    page.evaluate(f"physanim.seek({0.5 * state(page, 'spec')['durations']['takeoff']})")
    arrows = page.evaluate("""physanim.viewport.current.arrowsGroup.children
        .filter((a) => a.visible).map((a) => ({ point: a.userData.point, up: a.userData.force[1] }))""")
    assert arrows and all(a["up"] > 0 for a in arrows), arrows  # the floor pushes up

    # The phases on the timeline: drag the end of the take-off later; the jump is solved again.
    boundaries = page.locator(".phase-boundary")
    expect(boundaries).to_have_count(3)
    strip = page.locator(".phase-strip").bounding_box()
    b = boundaries.first.bounding_box()
    x, y = b["x"] + b["width"] / 2, b["y"] + b["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 0.08 * strip["width"], y, steps=6)
    page.mouse.up()
    page.wait_for_function("id => { const j = physanim.state.job; return j && j.id !== id && j.finished_at; }",
                           arg=undone["id"], timeout=SOLVE_MS)
    sent = state(page, "lastSubmittedSpec")
    assert sent["durations"]["takeoff"] > 0.4 + 0.03, sent["durations"]
    assert sent["warm_start"] == undone["id"]
    longer = state(page, "job")
    assert longer["status"] == "succeeded", longer.get("error")
    wait_for_new_motion(page, undone["id"], timeout=SOLVE_MS)
    assert state(page, "motion")["times"][-1] > state(page, "spec")["durations"]["takeoff"]
    page.locator(".app").screenshot(path=str(artifacts / "jump-longer-takeoff.png"))

    # The torque scale as a slider over the scene (the server marks it a scene slider): a click on its track at
    # 0.7 lowers every torque limit; the re-solve's motors stay inside the new limits.
    before = state(page, "motion")
    peak_before = max(abs(v) for v in before["forces"]["knee_motor"])
    slider = page.locator(".scene-slider[data-path='torque_scale'] input")
    expect(slider).to_be_visible()
    expect(page.locator(".scene-slider[data-path='base_mass_scale'] input")).to_be_visible()
    click_slider_at(page, slider, 0.7)
    scaled = wait_for_new_motion(page, longer["id"], timeout=SOLVE_MS)
    sent = state(page, "lastSubmittedSpec")
    assert 0.6 < sent["torque_scale"] < 0.8, sent["torque_scale"]
    assert sent["warm_start"] == longer["id"] and scaled["status"] == "succeeded", scaled.get("error")
    knee = max(abs(v) for v in state(page, "motion")["forces"]["knee_motor"])
    assert knee <= 10.0 * sent["torque_scale"] + 1e-6 < peak_before  # the knee's limit is 10 N m at scale 1
    page.locator(".app").screenshot(path=str(artifacts / "jump-torque-slider.png"))

    side_tab(page, "View")
    with page.expect_download() as d:
        page.get_by_role("button", name="glTF (.gltf)").click()
    tracks = gltf_animation(json.loads(open(d.value.path()).read()))  # the server's file of this job
    times, values = tracks[("base", "translation")]
    shown = state(page, "motion")
    assert len(times) == len(shown["times"])
    assert max(abs(a - b) for a, b in zip(values[-1], shown["bodies"]["base"]["position"][-1], strict=True)) < 1e-6
    assert unexpected(console_errors) == []

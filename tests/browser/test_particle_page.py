"""A person's path through the studio with the particle, in real Chromium against a live server:
load, solve, watch progress, play, scrub, speed, single-step, drag the end marker with the mouse,
see the new motion end where it was dropped (and the old one as a ghost), undo, redo; and an
invalid field explained next to the field."""

import json

from playwright.sync_api import Page, expect
from studio_page import CANVAS_STATS_JS, chroma, get_json, hex_rgb, side_tab, state, unexpected, wait_for_new_motion


def particle_x(page: Page) -> float:
    return page.evaluate("physanim.bodyPosition('particle')[0]")


def test_particle_path_solve_play_scrub_drag_undo(page: Page, physanim_server, console_errors, artifacts):
    page.goto("/?autosolve=0")
    # The kinds come from GET /api/tasks; the form is generated from the particle's schema.
    expect(page.get_by_label("task kind")).to_have_value("particle")
    expect(page.locator("[data-field=mass] label")).to_contain_text("kg")
    expect(page.locator("[data-field=max_force] input")).to_have_attribute("placeholder", "none")
    expect(page.locator(".status-text")).to_contain_text("Press Solve")

    # Solve, and the solver's progress arrives from the job's events.
    page.get_by_role("button", name="Solve", exact=True).click()
    job = wait_for_new_motion(page, None)
    assert job["status"] == "succeeded", job
    expect(page.locator(".status-badge")).to_have_text("succeeded")
    expect(page.locator(".progress")).to_contain_text("iteration")
    assert page.evaluate("physanim.state.job.progress.iteration") >= 1
    expect(page.locator(".progress-chart canvas")).to_have_count(1)
    expect(page.locator(".solver-report")).to_contain_text("objective")
    motion, spec = state(page, "motion"), state(page, "spec")
    assert abs(motion["coordinates"]["x"][-1] - spec["end"]) < 1e-6
    assert [h["name"] for h in motion["handles"]] == ["start", "end"]
    # the URL now reopens this result
    assert page.evaluate("location.search") == f"?job={job['id']}"

    # The canvas shows the sphere where the page says the particle is.
    page.evaluate(f"physanim.seek({motion['times'][-1] / 2})")
    page.wait_for_timeout(100)
    particle = page.evaluate("physanim.bodyPosition('particle')")
    assert abs(particle[0] - (spec["start"] + spec["end"]) / 2) < 0.1
    stats = page.evaluate(CANVAS_STATS_JS, page.evaluate(f"physanim.project({json.dumps(particle)})"))
    assert stats["width"] > 300 and stats["distinct"] > 50, stats
    sphere = chroma(hex_rgb(motion["model"]["bodies"][0]["geometry"][0]["color"]))
    assert any(max(abs(a - b) for a, b in zip(chroma(p), sphere, strict=True)) < 0.08 and sum(p) > 120
               for p in stats["around"]), f"no pixel of the sphere's colour at the particle: {stats['around']}"
    page.locator(".app").screenshot(path=str(artifacts / "particle-solved.png"))

    # Play: frames advance and the particle moves (counted, not timed) ...
    page.evaluate("physanim.seek(0)")
    page.get_by_role("button", name="play", exact=True).click()
    f0 = state(page, "framesRendered")
    x0 = particle_x(page)
    page.wait_for_function("f0 => physanim.state.framesRendered >= f0 + 5", arg=f0, timeout=20_000)
    assert state(page, "playing") and particle_x(page) != x0
    # ... and stop when paused (render on demand, no busy loop).
    page.get_by_role("button", name="pause", exact=True).click()
    page.wait_for_timeout(200)
    idle = state(page, "framesRendered")
    page.wait_for_timeout(500)
    assert state(page, "framesRendered") - idle <= 1

    # Scrub with the mouse: press on the scrubber and drag to three quarters of its track.
    box = page.locator(".scrub").bounding_box()
    y = box["y"] + box["height"] / 2
    page.mouse.move(box["x"] + 10, y)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.5, y, steps=5)
    page.mouse.move(box["x"] + box["width"] * 0.75, y, steps=5)
    page.mouse.up()
    t = state(page, "time")
    assert 0.6 < t / motion["times"][-1] < 0.9, t
    assert not state(page, "playing")
    i = max(k for k, tk in enumerate(motion["times"]) if tk <= t)
    assert motion["coordinates"]["x"][i] - 1e-6 <= particle_x(page) <= motion["coordinates"]["x"][i + 1] + 1e-6
    # Single-step: the next sample exactly; speed and loop are the timeline's controls.
    page.get_by_role("button", name="next sample", exact=True).click()
    assert state(page, "time") == motion["times"][i + 1]
    page.get_by_label("playback speed").select_option("0.5")
    assert page.evaluate("physanim.settings.timeScale") == 0.5
    page.locator("#timeline").get_by_label("loop").uncheck()
    assert page.evaluate("physanim.settings.loop") is False

    # Drag the end marker's X arrow along +x with real mouse events.
    old_end = spec["end"]
    page.evaluate("physanim.seek(0)")
    arrow = page.evaluate("physanim.gizmoArrow('X')")
    assert arrow is not None, "the end handle has no gizmo"
    page.mouse.move(arrow["x"], arrow["y"])
    page.mouse.down()
    for k in range(1, 16):
        page.mouse.move(arrow["x"] + 8 * k, arrow["y"])
    page.locator(".app").screenshot(path=str(artifacts / "particle-dragging.png"))
    page.mouse.up()

    dragged = wait_for_new_motion(page, job["id"])
    assert dragged["status"] == "succeeded", dragged
    sent = state(page, "lastSubmittedSpec")
    new_end = sent["end"]
    assert new_end > old_end + 0.05, (old_end, new_end)
    assert sent["start"] == spec["start"]  # only the bound field changed
    assert "warm_start" not in sent         # the particle's schema has no warm_start field
    assert get_json(f"{physanim_server.url}/api/jobs/{dragged['id']}")["spec"]["end"] == new_end
    motion = state(page, "motion")
    assert abs(motion["coordinates"]["x"][-1] - new_end) < 1e-6   # ends at the new target
    assert abs(motion["bodies"]["particle"]["position"][-1][0] - new_end) < 1e-6
    assert page.evaluate("physanim.handlePositions().end[0]") == new_end
    expect(page.locator("[data-field=end] input")).to_have_value(str(new_end))
    assert state(page, "playing"), "the new motion plays"

    # Before and after: the motion before the drag, as a ghost, then side by side (View tab).
    side_tab(page, "View")
    compare = page.locator("#gui .lil-controller", has_text="compare").locator("select")
    compare.select_option("ghost")
    ghost_end = page.evaluate("physanim.viewport.compare.motion.coordinates.x.at(-1)")
    assert abs(ghost_end - old_end) < 1e-6
    assert page.evaluate("physanim.viewport.compare.group.position.toArray()") == [0, 0, 0]
    compare.select_option("side by side")
    # Side by side on screen: the compared particle right of the current one at the same time, both in view.
    page.evaluate("physanim.seek(0)")
    here = page.evaluate("physanim.project(physanim.bodyPosition('particle'))")
    there = page.evaluate("""(() => { const o = physanim.viewport.compare.bodies.children
        .find((c) => c.userData.body === 'particle');
        return physanim.project(o.getWorldPosition(o.position.clone()).toArray()); })()""")
    canvas = page.locator("#viewport canvas").bounding_box()
    assert there["x"] - here["x"] > 100 and abs(there["y"] - here["y"]) < 0.5 * (there["x"] - here["x"]), (here, there)
    assert canvas["x"] < here["x"] and there["x"] < canvas["x"] + canvas["width"], (here, there, canvas)
    expect(page.locator("#plots")).to_contain_text("x (compared)")
    page.evaluate(f"physanim.seek({motion['times'][-1] * 0.6})")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "particle-after-drag-beside.png"))
    compare.select_option("off")
    assert page.evaluate("physanim.viewport.compare") is None

    # Ctrl+Z undoes the drag: the old end comes back and is solved again; Ctrl+Shift+Z redoes it.
    page.mouse.click(5, 5)  # focus the page, not a field
    page.keyboard.press("Control+z")
    undone = wait_for_new_motion(page, dragged["id"])
    assert state(page, "lastSubmittedSpec")["end"] == old_end
    assert abs(state(page, "motion")["coordinates"]["x"][-1] - old_end) < 1e-6
    page.keyboard.press("Control+Shift+z")
    wait_for_new_motion(page, undone["id"])
    assert abs(state(page, "motion")["coordinates"]["x"][-1] - new_end) < 1e-6

    assert unexpected(console_errors) == []


def test_an_invalid_field_is_explained_next_to_it(page: Page, physanim_server, console_errors, artifacts):
    page.goto("/?autosolve=0")
    mass = page.locator("[data-field=mass]")
    expect(mass).to_be_visible()

    # Text that is no number is refused here, next to the field; nothing is sent.
    mass.locator("input").fill("heavy")
    mass.locator("input").press("Enter")
    expect(mass.locator(".field-error")).to_have_text('"heavy" is not a number')
    assert state(page, "jobId") is None

    # A number the server refuses: its 422 in words, next to the field, and the field marked. Nothing
    # of this kind was solved yet, so the edit waits for Solve.
    mass.locator("input").fill("-1")
    mass.locator("input").press("Enter")
    expect(page.locator(".status-text")).to_contain_text("press Solve")
    assert state(page, "jobId") is None
    page.get_by_role("button", name="Solve", exact=True).click()
    expect(page.locator(".status-badge")).to_have_text("rejected")
    expect(mass.locator(".field-error")).to_contain_text("must be greater than 0")
    expect(mass.locator("input")).to_have_attribute("aria-invalid", "true")
    expect(page.locator("[data-field=end] .field-error")).to_be_hidden()
    page.locator(".app").screenshot(path=str(artifacts / "particle-422-form.png"))

    # Undo puts back the valid mass; it solves and the message goes away.
    page.mouse.click(5, 5)
    page.keyboard.press("Control+z")
    job = wait_for_new_motion(page, None)
    assert job["status"] == "succeeded"
    expect(mass.locator(".field-error")).to_be_hidden()
    expect(mass.locator("input")).to_have_value("1")

    # The raw JSON: not JSON is said there; a spec the server refuses, field by field.
    page.get_by_role("tab", name="JSON").click()
    editor = page.locator(".spec-text")
    editor.fill('{"kind": "particle", "mass": }')
    page.get_by_role("button", name="Solve", exact=True).click()
    expect(page.locator(".spec-errors")).to_contain_text("not valid JSON")
    editor.fill(json.dumps({"kind": "particle", "mass": 1.0, "steps": 2, "teleport": True}))
    page.get_by_role("button", name="Solve", exact=True).click()
    expect(page.locator(".spec-errors")).to_contain_text("steps")
    expect(page.locator(".spec-errors")).to_contain_text("teleport")
    page.get_by_role("tab", name="Form").click()
    expect(page.locator("[data-field=steps] .field-error")).to_contain_text("greater than or equal to 3")
    expect(page.locator(".form-errors")).to_contain_text("teleport: is not a field of this spec")
    # A 422 is a response the page expects; Chromium logs it as a failed request all the same.
    assert unexpected(console_errors, allowed=("422",)) == []

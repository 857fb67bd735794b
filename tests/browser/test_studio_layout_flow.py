"""The studio as a newcomer meets it (issue 21), its layout and flow, in real Chromium with a real mouse and
keyboard, on one page for the whole module: the 3D view keeps at least half the width or the height at
1440x900, 1024x640 and 390x844, and the status line stays in sight after an edit the server refuses; space
plays with a checkbox focused but not while typing, `?` shows the shortcuts and Esc closes them; picking
kinds solves nothing, undo and redo reopen the jobs that hold those specs' answers, Hold batches edits;
a solve pauses playback unless play is pressed; the camera follows a SIMBICON walk to its end."""

import json
from types import SimpleNamespace

import pytest
from playwright.sync_api import expect
from studio_page import side_tab, unexpected

WALK = {"kind": "control_graph", "graph": "simbicon_walk", "duration": 6}
RUN_MS = 240_000
SIZES = [(1440, 900), (1024, 640), (390, 844)]
NEW_MOTION = """(prev) => { const s = physanim.state;
  return s.job && s.motionJobId === s.jobId && s.jobId !== prev; }"""


@pytest.fixture(scope="module")
def studio(browser, physanim_server):
    context = browser.new_context(base_url=physanim_server.url, viewport={"width": 1440, "height": 900})
    page = context.new_page()
    errors: list[str] = []
    page.on("console", lambda m: errors.append(f"console: {m.text} [{(m.location or {}).get('url', '')}]")
            if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
    posts: list[dict] = []  # every spec the page submits
    page.on("request", lambda r: posts.append(r.post_data_json)
            if r.method == "POST" and r.url.endswith("/api/jobs") else None)
    page.goto("/")  # solves the default particle spec once
    page.wait_for_function(NEW_MOTION, arg=None, timeout=60_000)
    yield SimpleNamespace(page=page, errors=errors, posts=posts)
    context.close()


def in_viewport(page, box) -> bool:
    size = page.viewport_size
    return box is not None and box["y"] >= 0 and box["y"] + box["height"] <= size["height"] \
        and box["x"] >= 0 and box["x"] + box["width"] <= size["width"]


def test_the_view_keeps_its_share_and_the_status_stays_in_sight(studio, artifacts) -> None:
    page = studio.page
    first = page.evaluate("physanim.state.motionJobId")
    mass = page.locator("[data-field=mass] input")
    for w, h in SIZES:
        page.set_viewport_size({"width": w, "height": h})
        page.wait_for_timeout(300)
        page.evaluate("window.scrollTo(0, 0)")
        view = page.locator("#viewport").bounding_box()
        assert view["width"] >= w / 2 or view["height"] >= h / 2, (w, h, view)
        assert view["width"] >= 300 and view["height"] >= 250, (w, h, view)
        side_tab(page, "Task")
        # An edit the server refuses (the particle's kind is live: its result is shown, so it solves).
        mass.fill("-1")
        mass.press("Enter")
        expect(page.locator("#jobs .status-badge")).to_have_text("rejected")
        expect(page.locator("[data-field=mass] .field-error")).to_contain_text("greater than 0")
        status = page.locator("#jobs .status-text")
        expect(status).to_be_visible()
        assert in_viewport(page, status.bounding_box()), (w, h, status.bounding_box())
        assert in_viewport(page, page.locator("#jobs .status-badge").bounding_box())
        page.screenshot(path=str(artifacts / f"layout-{w}x{h}-422.png"))
        # Scrolled on through the tab (the side panel's, or the page's on a phone), it stays in sight.
        page.evaluate("document.querySelector('.side-panes').scrollTop = 1e6; window.scrollBy(0, 800)")
        page.wait_for_timeout(100)
        assert in_viewport(page, status.bounding_box()), (w, h, "scrolled", status.bounding_box())
        # Undo (focus off the field): mass 1 again, which the first job answered: reopened, not solved.
        sent = len(studio.posts)
        page.locator("#jobs .status-text").click()
        page.keyboard.press("Control+z")
        page.wait_for_function("id => physanim.state.motionJobId === id && physanim.state.jobId === id", arg=first)
        assert len(studio.posts) == sent
        page.evaluate("window.scrollTo(0, 0)")
        page.wait_for_timeout(200)
        page.screenshot(path=str(artifacts / f"layout-{w}x{h}.png"))
    page.set_viewport_size({"width": 1440, "height": 900})
    assert unexpected(studio.errors, allowed=("422",)) == []


def test_space_plays_from_a_checkbox_not_from_a_field_and_question_mark_lists_the_keys(studio, artifacts) -> None:
    page = studio.page
    page.evaluate("physanim.pause()")
    loop = page.locator("#timeline .loop input")
    was_looping = loop.is_checked()
    loop.focus()
    page.keyboard.press(" ")
    page.wait_for_function("physanim.state.playing === true")
    assert loop.is_checked() == was_looping, "space played; it did not tick the focused checkbox"
    page.get_by_role("button", name="pause", exact=True).focus()
    page.keyboard.press(" ")
    page.wait_for_function("physanim.state.playing === false")
    assert page.evaluate("document.activeElement.getAttribute('aria-label')") == "play"  # pressed once, not twice
    end = page.locator("[data-field=end] input")
    end.focus()
    page.keyboard.press(" ")
    page.wait_for_timeout(150)
    assert page.evaluate("physanim.state.playing") is False  # typing keeps its space
    end.press("Escape")
    page.locator("#jobs .status-text").click()

    expect(page.locator(".keys-button")).to_be_visible()  # the visible hint
    page.keyboard.press("?")
    overlay = page.get_by_role("dialog", name="keyboard shortcuts")
    expect(overlay).to_be_visible()
    expect(overlay).to_contain_text("play / pause")
    expect(overlay).to_contain_text("follow the root body")
    page.screenshot(path=str(artifacts / "keys-overlay.png"))
    page.keyboard.press("Escape")
    expect(overlay).to_be_hidden()
    page.locator(".keys-button").click()
    expect(overlay).to_be_visible()
    page.keyboard.press("Escape")
    expect(overlay).to_be_hidden()
    assert unexpected(studio.errors, allowed=("422",)) == []


def test_picking_kinds_solves_nothing_undo_reopens_and_hold_batches(studio) -> None:
    page = studio.page
    first = page.evaluate("physanim.state.motionJobId")
    sent = len(studio.posts)
    for kind in ("simulate", "inverse", "spacetime", "particle"):
        page.get_by_label("task kind").select_option(kind)
        page.wait_for_function(f"physanim.state.spec.kind === '{kind}'")
        page.wait_for_timeout(200)
    # Back on the particle: its spec's answer is the first job, shown again; nothing was submitted.
    page.wait_for_function("id => physanim.state.motionJobId === id", arg=first)
    assert len(studio.posts) == sent, studio.posts[sent:]

    # An edit once a result is shown solves it; undo reopens the first job, redo the second.
    end = page.locator("[data-field=end] input")
    end.fill("1.4")
    end.press("Enter")
    page.wait_for_function(NEW_MOTION, arg=first, timeout=60_000)
    second = page.evaluate("physanim.state.motionJobId")
    assert len(studio.posts) == sent + 1 and studio.posts[-1]["end"] == 1.4
    page.locator("#jobs .status-text").click()
    page.keyboard.press("Control+z")
    page.wait_for_function("id => physanim.state.motionJobId === id && physanim.state.jobId === id", arg=first)
    assert page.evaluate("physanim.state.spec.end") == 1.0
    assert page.evaluate("physanim.state.motion.coordinates.x.at(-1)") == pytest.approx(1.0, abs=1e-6)
    page.keyboard.press("Control+Shift+z")
    page.wait_for_function("id => physanim.state.motionJobId === id && physanim.state.jobId === id", arg=second)
    assert len(studio.posts) == sent + 1, "undo and redo reopened jobs; they solved nothing"

    # Hold: two edits, no solve until it is released; then one solve with both.
    hold = page.get_by_label("hold re-solving")
    hold.check()
    end.fill("1.3")
    end.press("Enter")
    duration = page.locator("[data-field=duration] input")
    duration.fill("1.2")
    duration.press("Enter")
    expect(page.locator("#jobs .status-text")).to_contain_text("Holding 2 edits")
    page.wait_for_timeout(300)
    assert len(studio.posts) == sent + 1
    hold.uncheck()
    page.wait_for_function(NEW_MOTION, arg=second, timeout=60_000)
    assert len(studio.posts) == sent + 2
    assert studio.posts[-1]["end"] == 1.3 and studio.posts[-1]["duration"] == 1.2

    # Compare (View tab): the pair is named over the view; another kind picked clears it.
    third = page.evaluate("physanim.state.motionJobId")
    side_tab(page, "View")
    compare = page.locator("#gui .lil-controller", has_text="compare").locator("select")
    compare.select_option("ghost")
    label = page.locator(".compare-label")
    expect(label).to_contain_text(f"Comparing job {third[:8]} (solid) with job {second[:8]}")
    assert page.evaluate("physanim.viewport.compare.motion.coordinates.x.at(-1)") == pytest.approx(1.4, abs=1e-6)
    side_tab(page, "Task")
    page.get_by_label("task kind").select_option("simulate")
    expect(label).to_be_hidden()
    assert page.evaluate("physanim.viewport.compare") is None
    page.get_by_label("task kind").select_option("particle")
    page.wait_for_function("id => physanim.state.motionJobId === id", arg=third)
    expect(label).to_be_hidden()
    assert page.evaluate("physanim.viewport.compare") is None
    side_tab(page, "View")
    compare.select_option("off")
    side_tab(page, "Task")
    assert len(studio.posts) == sent + 2
    assert unexpected(studio.errors, allowed=("422",)) == []


def test_a_solve_pauses_playback_and_the_camera_follows_a_walk(studio, artifacts) -> None:
    page = studio.page
    before = page.evaluate("physanim.state.motionJobId")
    page.evaluate("physanim.play()")
    assert page.evaluate("physanim.state.playing") is True
    side_tab(page, "Task")
    page.get_by_label("task kind").select_option("control_graph")
    page.get_by_role("tab", name="JSON").click()
    page.locator(".spec-text").fill(json.dumps(WALK))
    page.get_by_role("button", name="Solve", exact=True).click()
    page.wait_for_function(NEW_MOTION, arg=before, timeout=RUN_MS)
    job = page.evaluate("physanim.state.job")
    assert job["status"] == "succeeded", job
    root = page.evaluate("physanim.viewport.rootBody()")
    track = page.evaluate(f"physanim.state.motion.bodies[{json.dumps(root)}].position")
    travelled = abs(track[-1][0] - track[0][0]) + abs(track[-1][2] - track[0][2])
    assert travelled > 1.0, f"the walk goes somewhere ({travelled:.2f} m)"

    # An edit of the walk pauses its playback while the solve runs (the renderer would take the core);
    # play pressed during the solve plays.
    page.evaluate("physanim.play()")
    walked = page.evaluate("physanim.state.motionJobId")  # before the edit: its job may end within the next steps
    page.get_by_role("tab", name="Form").click()
    page.locator("[data-field=duration] input").fill("5.5")
    page.locator("[data-field=duration] input").press("Enter")
    page.wait_for_function("() => physanim.state.jobId && ['queued', 'running'].includes(physanim.state.job.status)",
                           timeout=30_000)
    assert page.evaluate("physanim.state.playing") is False
    page.get_by_role("button", name="play", exact=True).click()
    playing, status = page.evaluate("[physanim.state.playing, physanim.state.job.status]")
    if status in ("queued", "running"):
        assert playing is True, "the person pressed play: it plays while the solve runs"
    page.wait_for_function(NEW_MOTION, arg=walked, timeout=RUN_MS)
    page.locator("#jobs .status-text").click()
    page.keyboard.press("Control+z")  # back to the 6 s walk: reopened
    page.wait_for_function("id => physanim.state.motionJobId === id", arg=job["id"])

    # Follow on (View tab); play the walk to its end at 2x without looping.
    page.evaluate("physanim.pause(); physanim.seek(0)")
    side_tab(page, "View")
    page.locator("#gui .lil-controller", has_text="follow the root body").get_by_role("checkbox").check()
    page.get_by_label("playback speed").select_option("2")
    loop = page.locator("#timeline .loop input")
    if loop.is_checked():
        loop.uncheck()
    page.evaluate("window.__startCamera = physanim.viewport.camera.clone()")
    page.get_by_role("button", name="play", exact=True).click()
    page.wait_for_function("physanim.state.playing === false && physanim.state.time > 5.9", timeout=30_000)
    canvas = page.locator("#viewport canvas").bounding_box()
    at_end = page.evaluate(f"physanim.project(physanim.bodyPosition({json.dumps(root)}))")
    assert canvas["x"] < at_end["x"] < canvas["x"] + canvas["width"], (at_end, canvas)
    assert canvas["y"] < at_end["y"] < canvas["y"] + canvas["height"], (at_end, canvas)
    # Without following, the camera of the start would have lost it.
    lost = page.evaluate(f"""() => {{ const p = physanim.viewport.bodies.children
        .find((o) => o.userData.body === {json.dumps(root)})
        .getWorldPosition(physanim.viewport.camera.position.clone());
        const v = p.project(window.__startCamera); return Math.abs(v.x) > 1 || Math.abs(v.y) > 1; }}""")
    assert lost, "the walk leaves the starting view: following is what kept it in sight"
    page.wait_for_timeout(200)
    page.screenshot(path=str(artifacts / "walk-followed-end.png"))
    assert unexpected(studio.errors, allowed=("422",)) == []

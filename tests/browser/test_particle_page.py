"""The studio page with the particle, in real Chromium against a live server.

What a person would check: the page solves and draws the particle, plays it, and dragging the
end marker's arrow with the mouse re-solves and plays a motion that ends where it was dropped.
"""

import json
import urllib.request

from playwright.sync_api import Page, expect

SOLVE_TIMEOUT_MS = 60_000

# Pixel statistics of the viewport canvas (the renderer keeps its drawing buffer), and the
# colour around one page point.
CANVAS_STATS_JS = """(point) => {
  const c = document.querySelector('#viewport canvas');
  const t = document.createElement('canvas');
  t.width = c.width; t.height = c.height;
  const g = t.getContext('2d');
  g.drawImage(c, 0, 0);
  const data = g.getImageData(0, 0, c.width, c.height).data;
  const colors = new Set();
  for (let i = 0; i < data.length; i += 4 * 7) colors.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
  let around = null;
  if (point) {
    const r = c.getBoundingClientRect();
    const x = Math.round((point.x - r.left) * c.width / r.width);
    const y = Math.round((point.y - r.top) * c.height / r.height);
    const p = g.getImageData(x - 2, y - 2, 5, 5).data;
    around = [];
    for (let i = 0; i < p.length; i += 4) around.push([p[i], p[i + 1], p[i + 2]]);
  }
  return { width: c.width, height: c.height, distinct: colors.size, around,
           corner: Array.from(g.getImageData(2, 2, 1, 1).data.slice(0, 3)) };
}"""


def wait_for_new_motion(page: Page, previous_job_id: str | None) -> dict:
    """Waits until the page plays the result of a job other than `previous_job_id`; returns that job."""
    page.wait_for_function(
        """(prev) => { const s = window.physanim?.state;
             return s && s.job && s.motionJobId === s.jobId && s.jobId !== prev; }""",
        arg=previous_job_id, timeout=SOLVE_TIMEOUT_MS)
    return page.evaluate("physanim.state.job")


def state(page: Page, expr: str):
    return page.evaluate(f"physanim.state.{expr}")


def server_job(base: str, job_id: str) -> dict:
    with urllib.request.urlopen(f"{base}/api/jobs/{job_id}", timeout=10) as r:
        return json.load(r)


def hex_rgb(color: str) -> tuple[int, int, int]:
    return tuple(int(color[i:i + 2], 16) for i in (1, 3, 5))


def chroma(rgb) -> tuple[float, float, float]:
    total = sum(rgb) or 1
    return tuple(c / total for c in rgb)


def test_particle_page_solves_plays_and_resolves_after_a_drag(page: Page, physanim_server, console_errors, artifacts):
    page.goto("/")

    # On load the page solves the default spec once.
    first = wait_for_new_motion(page, None)
    assert first["status"] == "succeeded", first
    expect(page.locator(".status-badge")).to_have_text("succeeded")
    expect(page.locator(".status-text")).to_contain_text("Solved")
    expect(page.locator(".solver-report")).to_contain_text("iterations")
    expect(page.locator(".solver-report")).to_contain_text("objective")

    # The Solve button submits a new job for the spec in the editor.
    page.get_by_role("button", name="Solve", exact=True).click()
    job = wait_for_new_motion(page, first["id"])
    assert job["status"] == "succeeded"
    motion = state(page, "motion")
    spec = state(page, "spec")
    assert motion["kind"] == "particle"
    assert abs(motion["coordinates"]["x"][-1] - spec["end"]) < 1e-6
    assert [h["name"] for h in motion["handles"]] == ["start", "end"]

    # The canvas has drawn something, and the particle is where the page says it is.
    page.evaluate(f"physanim.seek({motion['times'][-1] / 2})")
    page.wait_for_function("physanim.state.framesRendered > 0")
    page.wait_for_timeout(100)
    particle = page.evaluate("physanim.bodyPosition('particle')")
    assert abs(particle[0] - spec["start"] - (spec["end"] - spec["start"]) / 2) < 0.1 * abs(spec["end"] - spec["start"])
    stats = page.evaluate(CANVAS_STATS_JS, page.evaluate(f"physanim.project({json.dumps(particle)})"))
    assert stats["width"] > 300 and stats["height"] > 200
    assert stats["distinct"] > 50, stats  # not a uniform fill: floor, grid, lights, the sphere
    sphere = chroma(hex_rgb(motion["model"]["bodies"][0]["geometry"][0]["color"]))
    near = [max(abs(a - b) for a, b in zip(chroma(p), sphere, strict=True)) < 0.08 and sum(p) > 120
            for p in stats["around"]]
    assert any(near), f"no pixel of the sphere's colour at the particle: {stats['around']}"
    page.locator(".app").screenshot(path=str(artifacts / "particle-solved.png"))

    # Frames advance while playing, and the particle moves on screen (counted, not timed:
    # software WebGL on a busy machine may draw only a few frames a second) ...
    page.evaluate("physanim.play()")
    f0, t0 = state(page, "framesRendered"), state(page, "time")
    x0 = page.evaluate("physanim.project(physanim.bodyPosition('particle')).x")
    page.wait_for_function("f0 => physanim.state.framesRendered >= f0 + 5", arg=f0, timeout=20_000)
    t1 = state(page, "time")
    x1 = page.evaluate("physanim.project(physanim.bodyPosition('particle')).x")
    assert state(page, "playing")
    assert t1 != t0 and x1 != x0
    # ... and stop when nothing moves (render on demand, no busy loop).
    page.evaluate("physanim.pause()")
    page.wait_for_timeout(200)
    idle = state(page, "framesRendered")
    page.wait_for_timeout(500)
    assert state(page, "framesRendered") - idle <= 1

    # Drag the end marker's X arrow along +x with real mouse events.
    old_end = spec["end"]
    assert page.evaluate("physanim.handlePositions().end[0]") == old_end
    page.evaluate("physanim.seek(0)")
    arrow = page.evaluate("physanim.gizmoArrow('X')")
    assert arrow is not None, "the end handle has no gizmo"
    page.mouse.move(arrow["x"], arrow["y"])
    page.mouse.down()
    for i in range(1, 16):
        page.mouse.move(arrow["x"] + 8 * i, arrow["y"])
    page.locator(".app").screenshot(path=str(artifacts / "particle-dragging.png"))
    page.mouse.up()

    dragged = wait_for_new_motion(page, job["id"])
    assert dragged["status"] == "succeeded", dragged
    sent = state(page, "lastSubmittedSpec")
    new_end = sent["end"]
    assert new_end > old_end + 0.05, (old_end, new_end)
    assert sent["start"] == spec["start"]  # only the bound field changed
    assert server_job(physanim_server.url, dragged["id"])["spec"]["end"] == new_end
    motion = state(page, "motion")
    assert abs(motion["coordinates"]["x"][-1] - new_end) < 1e-6
    assert abs(motion["coordinates"]["x"][-1] - old_end) > 0.05
    assert abs(motion["bodies"]["particle"]["position"][-1][0] - new_end) < 1e-6
    assert page.evaluate("physanim.handlePositions().end[0]") == new_end
    expect(page.locator(".spec-text")).to_have_value(json.dumps(sent, indent=2))
    assert state(page, "playing"), "the new motion plays"
    page.wait_for_timeout(300)
    page.locator(".app").screenshot(path=str(artifacts / "particle-after-drag.png"))

    # Ctrl+Z undoes the drag: the old end comes back and is solved again.
    page.mouse.click(5, 5)  # focus the page, not the editor
    page.keyboard.press("Control+z")
    undone = wait_for_new_motion(page, dragged["id"])
    assert undone["status"] == "succeeded"
    assert state(page, "lastSubmittedSpec")["end"] == old_end
    assert abs(state(page, "motion")["coordinates"]["x"][-1] - old_end) < 1e-6

    assert console_errors == []


def test_invalid_spec_is_explained_next_to_the_editor(page: Page, physanim_server, console_errors, artifacts):
    page.goto("/?autosolve=0")
    expect(page.locator(".status-text")).to_contain_text("Press Solve")
    editor = page.locator(".spec-text")
    errors = page.locator(".spec-errors")

    # Not JSON: said here, nothing sent.
    editor.fill('{"kind": "particle", "mass": }')
    page.get_by_role("button", name="Solve", exact=True).click()
    expect(errors).to_be_visible()
    expect(errors).to_contain_text("not valid JSON")
    assert state(page, "jobId") is None

    # JSON the server refuses: its 422 details, by field, in words.
    editor.fill(json.dumps({"kind": "particle", "mass": -1.0, "start": 0.0, "end": 1.0}))
    page.get_by_role("button", name="Solve", exact=True).click()
    expect(errors).to_contain_text("mass")
    expect(page.locator(".status-badge")).to_have_text("rejected")
    page.locator(".app").screenshot(path=str(artifacts / "particle-422.png"))

    # Fixed, it solves and the message goes away.
    editor.fill(json.dumps({"kind": "particle", "mass": 2.0, "start": 0.0, "end": 0.5, "steps": 40}))
    page.get_by_role("button", name="Solve", exact=True).click()
    job = wait_for_new_motion(page, None)
    assert job["status"] == "succeeded"
    expect(errors).to_be_hidden()
    assert abs(state(page, "motion")["coordinates"]["x"][-1] - 0.5) < 1e-6
    # A 422 is a response the page expects, but Chromium logs every failed request; only
    # errors of the page's own code count here.
    assert [e for e in console_errors if "422" not in e] == []

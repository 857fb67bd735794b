"""Live solving in real Chromium: while a Luxo jump solves, the server streams the solver's iterates and the page
draws each as the figure (in place of any motion on screen), its pose changing from one to the next, with
Cancel in reach; the result then replaces them. No console error."""

import json

from playwright.sync_api import Page
from studio_page import state, unexpected

# two hops: about 50 IPOPT iterations, over a second of solving, so several iterates at the default 5 a second
SPEC = {"kind": "jump", "model": "luxo", "target": {"x": 0.5}, "hops": 2, "steps": 80}
SOLVE_MS = 180_000  # a cold build on a busy 2-core machine

RECORD_JS = """() => {
  const r = window.__live = { iterates: [], motions: [] };
  const cancel = () => document.querySelector('[data-act=cancel]');
  physanim.bus.on('iterate', ({ iterate, job }) => r.iterates.push({
    job: job.id, iteration: iterate.iteration, at: performance.now(),
    cancel: !cancel().disabled && cancel().checkVisibility() }));
  physanim.bus.on('motion', ({ job }) => r.motions.push({ job: job.id, at: performance.now() }));
}"""


def test_a_live_solve_morphs_the_figure_through_its_iterates_before_the_result(page: Page, console_errors,
                                                                              artifacts) -> None:
    page.goto("/?autosolve=0")
    page.wait_for_function("window.physanim?.state?.ready === true")
    page.evaluate(RECORD_JS)
    page.get_by_label("task kind").select_option("jump")
    page.get_by_role("tab", name="JSON").click()
    page.locator(".spec-text").fill(json.dumps(SPEC))
    page.get_by_role("button", name="Solve", exact=True).click()
    # while it solves: the figure drawn from an iterate, the motion on screen (none here) out of the way
    page.wait_for_function("physanim.iterates.drawn && physanim.iterates.count >= 2", timeout=SOLVE_MS)
    page.screenshot(path=str(artifacts / "live_iterates.png"))
    page.wait_for_function("() => { const s = physanim.state; return s.jobId && s.motionJobId === s.jobId; }",
                           timeout=SOLVE_MS)
    job = state(page, "job")
    assert job["status"] == "succeeded", job
    live = page.evaluate("window.__live")
    shown = next(m["at"] for m in live["motions"] if m["job"] == job["id"])
    received = [it for it in live["iterates"] if it["job"] == job["id"]]
    drawn = [d for d in page.evaluate("physanim.iterates.log") if d["jobId"] == job["id"] and d["at"] < shown]
    assert len(drawn) >= 3, (received, drawn)
    assert all(it["at"] < shown for it in received)  # none after the result
    assert all(it["cancel"] for it in received)  # Cancel could be pressed at every one
    iterations = [d["iteration"] for d in drawn]
    assert iterations == sorted(set(iterations)), iterations

    def moved(a: dict, b: dict) -> float:  # the largest move of a body between two drawn poses (m)
        return max(sum((x - y) ** 2 for x, y in zip(a["positions"][n], b["positions"][n], strict=True)) ** 0.5
                   for n in a["positions"])
    steps = [moved(a, b) for a, b in zip(drawn, drawn[1:], strict=False)]
    assert sum(s > 1e-3 for s in steps) >= 2, steps  # the drawn pose changed between them
    # the result replaced them: no iterate figure, the motion's own layer shown
    assert page.evaluate("!physanim.iterates.drawn && physanim.viewport.current.group.visible")
    assert page.locator(".iterate-label").is_hidden()
    assert unexpected(console_errors) == []

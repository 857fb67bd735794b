"""The job panel says what a job is doing: never "waiting for a worker" once the job runs (a solver build
shows as running), and the solver report under the status belongs to the job on screen: a new Solve hides
the previous job's report until its own result arrives."""

import json

from playwright.sync_api import Page
from studio_page import side_tab, solve_in_page, unexpected, wait_for_new_motion

SPEC = {"kind": "fish", "learn": {"generations": 6, "seed": 1}, "duration": 3.0}

WATCH = """() => {
  window.__statusLog = [];
  const text = document.querySelector('#jobs .status-text');
  const report = document.querySelector('#results .solver-report');
  const note = () => window.__statusLog.push({ text: text.textContent, status: physanim.state.job?.status ?? null,
                                               report: !report.hidden });
  new MutationObserver(note).observe(text, { childList: true, characterData: true, subtree: true });
  note();
}"""


def test_waits_are_labelled_as_they_are_and_reports_belong_to_their_job(page: Page, physanim_server,
                                                                        console_errors) -> None:
    job, _ = solve_in_page(page, SPEC, "true", timeout=180_000)
    page.evaluate(WATCH)
    page.locator(".spec-text").fill(json.dumps({**SPEC, "learn": {"generations": 6, "seed": 2}}))
    page.get_by_role("button", name="Solve", exact=True).click()
    wait_for_new_motion(page, job["id"], timeout=180_000)
    log = page.evaluate("window.__statusLog")
    texts = [e["text"] for e in log]
    preparing = [i for i, t in enumerate(texts) if t.startswith("Running: preparing the solver")]
    solving = [i for i, t in enumerate(texts) if t.startswith("Solving")]
    assert preparing and solving and preparing[0] < solving[0], texts  # running is said before any progress
    assert not [e for e in log if e["status"] == "running" and e["text"].startswith("Queued")], log
    waiting = [e for e in log if e["status"] in ("queued", "running") or e["text"].startswith("Submitting")]
    assert waiting and not [e for e in waiting if e["report"]], log
    side_tab(page, "Results")
    assert page.locator("#results .solver-report").is_visible()  # the new job's own report, once it is done
    assert unexpected(console_errors) == []

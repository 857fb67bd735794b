"""A tune job's result in the studio: the Results tab lists the tuned numbers, and "Open the tuned ... spec"
makes the tuned task the current spec (one undoable edit) with those numbers in it."""

import json
from pathlib import Path

from playwright.sync_api import Page
from studio_page import side_tab, solve_in_page, state, unexpected

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "tune_tracking_gains.json"


def test_the_tuned_numbers_are_shown_and_open_as_a_spec(page: Page, physanim_server, console_errors) -> None:  # noqa: ANN001
    spec = json.loads(EXAMPLE.read_text())
    spec["cma"] = {"generations": 3, "population": 6, "seed": 1}  # a small search: the numbers are the point
    job, motion = solve_in_page(page, spec, "s.motion && s.motion.kind === 'tune'", timeout=120_000)
    tuned = motion["solver_state"]["tuned"]
    side_tab(page, "Results")
    table = page.locator("#results .tuned")
    assert table.is_visible()
    text = table.inner_text()
    assert "arm.kp" in text and "arm.kd" in text
    page.get_by_role("button", name="Open the tuned tracking spec").click()
    page.wait_for_function("physanim.state.spec.kind === 'tracking'")
    gains = state(page, "spec")["objects"][0]["gains"]
    assert gains["kp"] == tuned["arm.kp"] and gains["kd"] == tuned["arm.kd"]
    page.keyboard.press("Control+z")  # one edit: undo brings the tune spec back
    page.wait_for_function("physanim.state.spec.kind === 'tune'")
    assert unexpected(console_errors) == []

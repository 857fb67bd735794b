"""The studio's tools around a result: a URL that reopens a job, the jobs panel (reopen, compare
two), and exports (the Motion as JSON, a screenshot; the server's files: test_export_menu.py), in real
Chromium against a live server."""

import json
import urllib.request

import pytest
from playwright.sync_api import Page, expect
from studio_page import side_tab, state, submit_and_wait, unexpected

SPEC = {"kind": "particle", "mass": 1.0, "start": 0.0, "duration": 1.0, "steps": 40}


@pytest.fixture(scope="module")
def two_jobs(physanim_server):
    a = submit_and_wait(physanim_server.url, {**SPEC, "end": 1.0})
    b = submit_and_wait(physanim_server.url, {**SPEC, "end": 1.5})
    assert a["status"] == b["status"] == "succeeded"
    return a, b


def job_count(base: str) -> int:
    with urllib.request.urlopen(f"{base}/api/jobs?limit=1", timeout=10) as r:
        return json.load(r)["count"]


def test_a_url_reopens_a_job_and_the_jobs_panel_compares_two(page: Page, physanim_server, two_jobs, console_errors,
                                                              artifacts):
    a, b = two_jobs
    before = job_count(physanim_server.url)
    page.goto(f"/?job={b['id']}")
    page.wait_for_function("id => physanim.state.motionJobId === id", arg=b["id"], timeout=30_000)
    assert state(page, "spec")["end"] == 1.5
    assert abs(state(page, "motion")["coordinates"]["x"][-1] - 1.5) < 1e-6
    expect(page.locator("[data-field=end] input")).to_have_value("1.5")
    expect(page.locator(".status-badge")).to_have_text("succeeded")
    page.wait_for_timeout(500)
    assert job_count(physanim_server.url) == before, "reopening a job does not solve it again"

    # The jobs panel lists both with status, objective and run time; open the first, compare both.
    side_tab(page, "Jobs")
    rows = page.locator(".history-list li")
    expect(rows.filter(has_text=a["id"][:8])).to_contain_text("succeeded")
    expect(rows.filter(has_text=a["id"][:8])).to_contain_text("obj ")
    rows.filter(has_text=a["id"][:8]).get_by_role("button", name="open").click()
    page.wait_for_function("id => physanim.state.motionJobId === id", arg=a["id"])
    assert page.evaluate("location.search") == f"?job={a['id']}"
    rows.filter(has_text=a["id"][:8]).get_by_role("checkbox").check()
    rows.filter(has_text=b["id"][:8]).get_by_role("checkbox").check()
    page.get_by_role("button", name="Compare 2").click()
    page.wait_for_function("() => physanim.viewport.compare !== null")
    assert state(page, "motionJobId") == a["id"]
    assert abs(page.evaluate("physanim.viewport.compare.motion.coordinates.x.at(-1)") - 1.5) < 1e-6
    assert page.evaluate("physanim.settings.compare") == "ghost"
    page.evaluate("physanim.seek(0.7)")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "particle-compare-two.png"))
    assert unexpected(console_errors) == []


def test_exports_json_and_a_screenshot(page: Page, physanim_server, two_jobs, console_errors):
    a, _ = two_jobs
    page.goto(f"/?job={a['id']}")
    page.wait_for_function("id => physanim.state.motionJobId === id", arg=a["id"], timeout=30_000)

    # The Motion as JSON: exactly the server's stored result (View tab, Export).
    side_tab(page, "View")
    with page.expect_download() as d:
        page.get_by_role("button", name="Motion (.json)").click()
    with urllib.request.urlopen(f"{physanim_server.url}/api/jobs/{a['id']}/result", timeout=10) as r:
        assert open(d.value.path()).read() == r.read().decode()

    with page.expect_download() as d:
        page.get_by_role("button", name="screenshot (.png)").click()
    png = open(d.value.path(), "rb").read()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    assert unexpected(console_errors) == []

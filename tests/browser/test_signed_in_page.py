"""The studio on a server that requires API keys (PHYSANIM_REQUIRE_KEYS): the page asks for a key in words
when the server refuses it, keeps it across a reload, sends it with every request (the job's events
too: they are read with fetch, which can send it), and solves as that key's owner."""

import json

import httpx
import pytest
from playwright.sync_api import Page
from studio_page import unexpected
from support import start_server

KEY = "key-of-the-signed-in-page-test"
SPEC = {"kind": "particle"}


@pytest.fixture(scope="module")
def keyed_server(tmp_path_factory: pytest.TempPathFactory):  # noqa: ANN201
    server = start_server(tmp_path_factory.mktemp("keyed"), PHYSANIM_REQUIRE_KEYS="1", PHYSANIM_ADMIN_KEY=KEY)
    yield server
    server.stop()


def test_the_page_signs_in_and_solves_as_the_keys_owner(page: Page, keyed_server, console_errors,  # noqa: ANN001
                                                        artifacts) -> None:  # noqa: ANN001
    answered: list[tuple[str, int]] = []
    page.on("response", lambda r: answered.append((r.url, r.status)))
    page.goto(f"{keyed_server.url}/?autosolve=0")
    dialog = page.locator("dialog.signin")
    dialog.wait_for(state="visible", timeout=30_000)
    assert "needs an API key" in dialog.locator(".signin-why").inner_text()
    page.screenshot(path=str(artifacts / "signin.png"))
    dialog.get_by_label("API key").fill(KEY)
    dialog.get_by_role("button", name="Sign in").click()
    page.wait_for_function("window.physanim?.state?.ready === true", timeout=30_000)
    page.get_by_label("task kind").select_option("particle")
    page.get_by_role("tab", name="JSON").click()
    page.locator(".spec-text").fill(json.dumps(SPEC))
    page.get_by_role("button", name="Solve", exact=True).click()
    page.wait_for_function("() => { const s = physanim.state; return s.jobId && s.motionJobId === s.jobId; }",
                           timeout=60_000)
    job = page.evaluate("physanim.state.job")
    assert job["status"] == "succeeded", job
    streams = [status for url, status in answered if url.endswith(f"/api/jobs/{job['id']}/events")]
    assert streams and set(streams) == {200}, answered  # the event stream carried the key
    with httpx.Client(base_url=keyed_server.url, timeout=30) as client:
        assert client.get(f"/api/jobs/{job['id']}").status_code == 401  # the job is not open to all
        mine = client.get(f"/api/jobs/{job['id']}", headers={"Authorization": f"Bearer {KEY}"})
        assert mine.status_code == 200
    page.reload()
    page.wait_for_function("window.physanim?.state?.ready === true", timeout=30_000)
    assert not dialog.is_visible()  # the key was kept
    allowed = ("401", "Unauthorized")  # the refused requests before signing in
    assert unexpected(console_errors, allowed) == []

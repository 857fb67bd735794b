"""The API over a real uvicorn server: submit, follow, fetch, cancel, restart, and bad input."""

import time
from pathlib import Path

import httpx
import numpy as np
import pytest
from support import read_events
from support import wait_for_job as wait_for

PARTICLE = {"kind": "particle", "mass": 2.0, "start": 0.0, "end": 1.5, "duration": 1.0, "steps": 80}
# Big enough that IPOPT iterates for a while (the force bound makes it an interior-point solve).
SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}






def test_submit_follow_and_fetch(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.post("/api/jobs", json=PARTICLE)
        assert response.status_code == 202
        job = response.json()
        assert job["status"] in ("queued", "running") and job["kind"] == "particle"
        events = read_events(f"{shared_server.url}/api/jobs/{job['id']}/events")
        kinds = [k for k, _ in events]
        assert kinds[-1] == "status" and kinds.count("status") == 1 and "progress" in kinds
        iterations = [d["iteration"] for k, d in events if k == "progress"]
        assert iterations == sorted(iterations)
        final = events[-1][1]
        assert final["status"] == "succeeded" and final["id"] == job["id"]
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
        assert motion["solver"]["status"] == "succeeded"
        assert motion["coordinates"]["x"][-1] == pytest.approx(1.5, abs=1e-9)
        assert len(motion["times"]) == 80 == len(motion["forces"]["f"]) == len(motion["bodies"]["particle"]["position"])
        listed = client.get("/api/jobs", params={"limit": 5}).json()
        assert listed["count"] >= 1 and listed["data"][0]["id"] == job["id"]


def test_jobs_are_listed_newest_first_and_paginated(live_server) -> None:
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        ids = [client.post("/api/jobs", json={**PARTICLE, "end": 1.0 + k}).json()["id"] for k in range(3)]
        page1 = client.get("/api/jobs", params={"limit": 2}).json()
        page2 = client.get("/api/jobs", params={"limit": 2, "offset": 2}).json()
        assert page1["count"] == 3
        assert [j["id"] for j in page1["data"] + page2["data"]] == ids[::-1]


def test_infeasible_job_is_reported_with_violated_constraints(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        job = client.post("/api/jobs", json={**PARTICLE, "max_force": 1.0}).json()
        job = wait_for(client, job["id"], ("succeeded", "infeasible", "failed"))
        assert job["status"] == "infeasible"
        assert job["error"]["code"] == "infeasible" and "violated" in job["error"]["message"]
        assert job["error"]["details"]["violated_constraints"]
        motion = client.get(f"/api/jobs/{job['id']}/result").json()  # the last iterate is still playable
        assert motion["solver"]["status"] == "infeasible" and len(motion["times"]) == 80


def test_cancel_a_running_job(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        job = client.post("/api/jobs", json=SLOW).json()
        wait_for(client, job["id"], ("running",))
        deadline = time.monotonic() + 120
        while client.get(f"/api/jobs/{job['id']}").json()["progress"] is None:  # it is really iterating
            assert time.monotonic() < deadline
            time.sleep(0.05)
        response = client.post(f"/api/jobs/{job['id']}/cancel")
        assert response.status_code == 200
        job = wait_for(client, job["id"], ("cancelled", "succeeded", "failed", "infeasible"))
        assert job["status"] == "cancelled", job
        assert client.post(f"/api/jobs/{job['id']}/cancel").status_code == 409
        # the server keeps serving
        again = client.post("/api/jobs", json=PARTICLE).json()
        assert wait_for(client, again["id"], ("succeeded",))["status"] == "succeeded"


def test_cancel_a_queued_job(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        first = client.post("/api/jobs", json=SLOW).json()  # occupies the one job slot of a 2-core machine
        queued = [client.post("/api/jobs", json=PARTICLE).json() for _ in range(3)]
        response = client.post(f"/api/jobs/{queued[-1]['id']}/cancel")
        assert response.status_code == 200
        job = wait_for(client, queued[-1]["id"], ("cancelled", "succeeded"))
        client.post(f"/api/jobs/{first['id']}/cancel")
        assert job["status"] == "cancelled"
        assert client.get(f"/api/jobs/{job['id']}/result").status_code == 404


def test_unknown_and_unfinished(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        for path in ("/api/jobs/nope", "/api/jobs/nope/result", "/api/jobs/nope/events"):
            response = client.get(path)
            assert response.status_code == 404 and "nope" in response.json()["detail"]
        assert client.post("/api/jobs/nope/cancel").status_code == 404
        job = client.post("/api/jobs", json=SLOW).json()
        response = client.get(f"/api/jobs/{job['id']}/result")
        assert response.status_code == 409
        assert job["id"] in response.json()["detail"] and ("queued" in response.text or "running" in response.text)
        client.post(f"/api/jobs/{job['id']}/cancel")


@pytest.mark.parametrize(("body", "field", "words"), [
    ({**PARTICLE, "mass": 0}, "mass", "greater than 0"),
    ({**PARTICLE, "mass": -1}, "mass", "greater than 0"),
    ({k: v for k, v in PARTICLE.items() if k != "duration"} | {"duration": None}, "duration", "number"),
    ({k: v for k, v in PARTICLE.items() if k != "kind"}, "kind", "needs a 'kind'|required"),
    ({**PARTICLE, "kind": "teleport"}, "kind", "unknown task kind"),
    ({**PARTICLE, "steps": 10**9}, "steps", "at most"),
    ({**PARTICLE, "steps": 2}, "steps", "greater than or equal to 3"),
    ({**PARTICLE, "colour": "red"}, "colour", "not a field"),
    ({**PARTICLE, "solver": "seed-sqp", "max_force": 3}, "max_force", "ipopt"),
])
def test_bad_specs_get_422_naming_the_field(shared_server, body: dict, field: str, words: str) -> None:
    import re

    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        before = client.get("/api/jobs").json()["count"]
        response = client.post("/api/jobs", json=body)
        assert response.status_code == 422
        payload = response.json()
        assert field in [d["field"] for d in payload["detail"]]
        assert re.search(words, payload["message"]), payload["message"]
        assert client.get("/api/jobs").json()["count"] == before  # no half-written row


@pytest.mark.parametrize(("raw", "field", "words"), [
    ('{"kind": "particle", "mass": NaN}', "mass", "finite"),
    ('{"kind": "particle", "mass": Infinity}', "mass", "finite"),
    ('{"kind": "particle", "mass": ', "", "not valid JSON"),
    ("[1, 2]", "", "dictionary|object|kind"),
])
def test_malformed_json_and_nan(shared_server, raw: str, field: str, words: str) -> None:
    import re

    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.post("/api/jobs", content=raw, headers={"content-type": "application/json"})
        assert response.status_code == 422
        payload = response.json()
        assert field in [d["field"] for d in payload["detail"]]
        assert re.search(words, payload["message"]), payload["message"]
        assert client.get("/api/health").json()["status"] == "ok"


def test_a_restart_keeps_finished_jobs_and_results(server_factory, tmp_path: Path) -> None:
    data = tmp_path / "store"
    server = server_factory(data)
    with httpx.Client(base_url=server.url, timeout=30) as client:
        job = client.post("/api/jobs", json=PARTICLE).json()
        wait_for(client, job["id"], ("succeeded",))
        before = client.get(f"/api/jobs/{job['id']}/result").json()
    server.stop()
    server = server_factory(data)
    with httpx.Client(base_url=server.url, timeout=30) as client:
        assert client.get(f"/api/jobs/{job['id']}").json()["status"] == "succeeded"
        after = client.get(f"/api/jobs/{job['id']}/result").json()
    np.testing.assert_array_equal(before["coordinates"]["x"], after["coordinates"]["x"])


def test_health_docs_and_page(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        assert client.get("/api/health").json()["engine"] == "embedded"
        assert client.get("/docs").status_code == 200
        assert client.get("/openapi.json").json()["info"]["title"] == "physanim"
        page = client.get("/")
        assert page.status_code == 200 and "<canvas" in page.text.lower() or "importmap" in page.text
        assert client.get("/node_modules/three/build/three.module.js").status_code == 200


def test_the_event_stream_says_when_a_job_starts_running(shared_server) -> None:
    """A `job` event carries each status an unfinished job passes through, so a solver build shows as running
    (not as waiting in the queue) before the first progress; then progress, then one `status`."""
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        job = client.post("/api/jobs", json={"kind": "fish", "learn": {"generations": 3}, "duration": 3.0}).json()
        events = read_events(f"{shared_server.url}/api/jobs/{job['id']}/events", timeout=180)
    kinds = [k for k, _ in events]
    running = [i for i, (k, d) in enumerate(events) if k == "job" and d["status"] == "running"]
    assert running and running[0] < kinds.index("progress"), kinds[:5]
    assert kinds[-1] == "status" and kinds.count("status") == 1 and events[-1][1]["status"] == "succeeded"

"""Event streams are capped per owner (issue 20): over PHYSANIM_MAX_EVENT_STREAMS open streams, a 429 with
Retry-After that says why; a closed stream gives its place back. The streams themselves are pushed (see
tests/jobs/test_signals.py): one following a job hears its status change at once."""

import time

import httpx
from support import wait_for_job

SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}


def test_an_owner_holds_at_most_its_streams_and_a_closed_one_gives_its_place_back(server_factory) -> None:  # noqa: ANN001
    server = server_factory(PHYSANIM_MAX_EVENT_STREAMS="2")
    with httpx.Client(base_url=server.url, timeout=30) as client:
        job = client.post("/api/jobs", json=SLOW).json()
        url = f"/api/jobs/{job['id']}/events"
        with client.stream("GET", url) as first, client.stream("GET", url) as second:
            assert first.status_code == second.status_code == 200
            with client.stream("GET", url) as third:
                assert third.status_code == 429 and int(third.headers["Retry-After"]) >= 1
                assert "PHYSANIM_MAX_EVENT_STREAMS" in third.read().decode()
            # the first stream hears the job start (or its first progress) as it happens
            line = next(line for line in first.iter_lines() if line.startswith("event:"))
            assert line in ("event: job", "event: progress")
        deadline = time.monotonic() + 5  # both closed: their places are given back as the server sees them go
        status = None
        while time.monotonic() < deadline:
            with client.stream("GET", url) as again:
                status = again.status_code
            if status == 200:
                break
            time.sleep(0.2)
        assert status == 200
        client.post(f"/api/jobs/{job['id']}/cancel")
        assert wait_for_job(client, job["id"], ("cancelled", "succeeded"))["status"] in ("cancelled", "succeeded")

"""Through the API: a figure that starts inside the floor is a 422 at q0 that says so and how high to put it;
a simulation that blows up is a failed job whose error says why (never `succeeded` without a word); the
presets run without a q0."""

from __future__ import annotations

import httpx
from support import wait_for_job


def test_a_biped_inside_the_floor_is_a_422_at_q0(shared_server) -> None:
    response = httpx.post(f"{shared_server.url}/api/jobs", json={"kind": "simulate", "model": "biped"}, timeout=30)
    assert response.status_code == 422, response.text
    [entry] = response.json()["detail"]
    assert entry["field"] == "q0" and "starts inside the floor" in entry["msg"] and "base_y = 0.981" in entry["msg"]


def test_a_blown_up_simulation_is_a_failed_job_that_says_why(shared_server) -> None:
    spec = {"kind": "simulate", "model": "biped", "q0": {"base_y": 0.975}, "v0": {"base_y": -30.0}, "duration": 0.3}
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        done = wait_for_job(client, job["id"], ("succeeded", "failed"), timeout=120)
        assert done["status"] == "failed"
        assert "the simulation blew up" in done["error"]["message"]
        assert "times the figure's weight" in done["error"]["message"]
        assert client.get("/api/health").status_code == 200


def test_the_walk_preset_runs_without_a_q0(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json={"kind": "control_graph", "graph": "simbicon_walk", "duration": 3.0})
        assert job.status_code == 202, job.text
        assert wait_for_job(client, job.json()["id"], ("succeeded", "failed"), timeout=180)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job.json()['id']}/result").json()
    assert motion["validity"]["max_contact_normal_N"] < 5 * 520  # a walk's footfalls, not a launch

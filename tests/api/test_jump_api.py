"""The Luxo jump over a live server: submit, follow, fetch the Motion, and re-solve warm-started
from the previous job after moving the target (what the page does when the marker is dragged)."""

import httpx
from support import read_events
from support import wait_for_job as wait_for

JUMP = {"kind": "jump", "model": "luxo", "target": {"x": 0.3}}


def test_submit_a_jump_follow_it_and_re_solve_warm(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        response = client.post("/api/jobs", json=JUMP)
        assert response.status_code == 202
        first = response.json()
        events = read_events(f"{shared_server.url}/api/jobs/{first['id']}/events", timeout=300)
        progress = [d for k, d in events if k == "progress"]
        assert events[-1][0] == "status" and events[-1][1]["status"] == "succeeded", events[-1]
        assert progress and "dual infeasibility" in progress[-1]["message"]
        assert progress[-1]["constraint_violation"] < 1e-6
        motion = client.get(f"/api/jobs/{first['id']}/result").json()
        assert motion["kind"] == "jump" and motion["solver"]["status"] == "succeeded"
        (handle,) = motion["handles"]
        assert handle["bind"] == {"x": "target.x"} and handle["position"][0] == 0.3
        assert {"ankle_motor", "contact:heel:normal", "contact:toe:tangent_x"} <= set(motion["forces"])
        assert motion["validity"]["resimulated_flight_landing_error_m"] < 0.01
        assert motion["solver_state"]["structure"] and not motion["solver_state"]["warm_started"]

        moved = {**JUMP, "target": {"x": 0.4}}
        ids = [client.post("/api/jobs", json={**moved, "warm_start": first["id"]}).json()["id"],
               client.post("/api/jobs", json=moved).json()["id"]]
        for job_id in ids:
            job = wait_for(client, job_id, ("succeeded", "infeasible", "failed"), timeout=300)
            assert job["status"] == "succeeded", job
        warm, cold = (client.get(f"/api/jobs/{job_id}/result").json() for job_id in ids)
        assert warm["solver_state"]["warm_started"] and not cold["solver_state"]["warm_started"]
        assert warm["solver_state"]["structure"] == motion["solver_state"]["structure"]
        assert warm["solver"]["iterations"] < cold["solver"]["iterations"]
        assert warm["handles"][0]["position"][0] == 0.4


def test_a_heavier_base_re_solves_the_same_structure_warm(shared_server) -> None:
    """The base-mass slider: the factor is a value of the problem, so the edit keeps the structure (no new
    solver) and starts from the last job's optimum; a spacetime spec scales bodies by name the same way."""
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        first = client.post("/api/jobs", json=JUMP).json()["id"]
        assert wait_for(client, first, ("succeeded", "infeasible", "failed"), timeout=300)["status"] == "succeeded"
        heavy = client.post("/api/jobs", json={**JUMP, "base_mass_scale": 1.5, "warm_start": first}).json()["id"]
        assert wait_for(client, heavy, ("succeeded", "infeasible", "failed"), timeout=300)["status"] == "succeeded"
        before, after = (client.get(f"/api/jobs/{j}/result").json() for j in (first, heavy))
        assert after["solver_state"]["warm_started"]
        assert after["solver_state"]["structure"] == before["solver_state"]["structure"]
        assert after["solver"]["setup_s"] < 0.5  # the solver was built by the first job
        assert after["solver"]["objective"] > before["solver"]["objective"]
        response = client.post("/api/jobs", json={"kind": "spacetime", "model": "luxo", "mass_scales": {"lid": 2.0},
                                                  "phases": [{"name": "stand", "steps": 4, "duration": 0.2}]})
        assert response.status_code == 422 and "no body named ['lid']" in response.text
        assert [d["field"] for d in response.json()["detail"]] == ["mass_scales"]


def test_bad_jump_specs_name_the_field(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.post("/api/jobs", json={**JUMP, "target": {"x": 9.0}})
        assert response.status_code == 422
        assert "target.x" in [d["field"] for d in response.json()["detail"]]
        response = client.post("/api/jobs", json={**JUMP, "model": "pendulum"})
        assert response.status_code == 422 and "model" in [d["field"] for d in response.json()["detail"]]

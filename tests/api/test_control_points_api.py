"""Control-point spacetime over a live server: a bspline solve with its control points, a window
re-solve that leaves the rest of the motion as it was, transitions between jobs' motions and the
examples as they are; bad windows and clips are 422s at their field."""

import json
from pathlib import Path

import httpx
import numpy as np
from support import wait_for_job

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PENDULUM = {"kind": "spacetime", "model": "pendulum", "transcription": "bspline",
            "phases": [{"name": "swing", "steps": 40, "duration": 2.0}],
            "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                            {"type": "pose", "name": "middle", "at": 1.0, "q": {"hinge": 1.0}},
                            {"type": "pose", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0.0}}]}


def submitted(client: httpx.Client, spec: dict, timeout: float = 300) -> tuple[dict, dict]:
    """The finished job (with the spec as the server keeps it) and its Motion."""
    response = client.post("/api/jobs", json=spec)
    assert response.status_code == 202, response.text
    job = wait_for_job(client, response.json()["id"], timeout=timeout)
    assert job["status"] == "succeeded", job
    return job, client.get(f"/api/jobs/{job['id']}/result").json()


def solved(client: httpx.Client, spec: dict, timeout: float = 300) -> tuple[str, dict]:
    job, motion = submitted(client, spec, timeout)
    return job["id"], motion


def fields(response: httpx.Response) -> list[str]:
    assert response.status_code == 422, response.text
    return [d["field"] for d in response.json()["detail"]]


def test_a_window_re_solve_leaves_the_rest_of_the_motion(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        first_id, first = solved(client, PENDULUM)
        points = first["control_points"]
        assert len(points["times"]) == 43 and len(points["coordinates"]["hinge"]) == 43
        edited = json.loads(json.dumps(PENDULUM))
        edited["constraints"][1]["q"]["hinge"] = 1.5
        _, again = solved(client, {**edited, "warm_start": first_id, "window": {"t0": 0.5, "t1": 1.5}})
        assert again["solver_state"]["warm_started"]
        t, before, after = (np.asarray(z) for z in (first["times"], first["coordinates"]["hinge"],
                                                      again["coordinates"]["hinge"]))
        outside = (t < 0.5) | (t > 1.5)
        np.testing.assert_allclose(after[outside], before[outside], atol=1e-9)
        assert abs(after[np.argmin(np.abs(t - 1.0))] - 1.5) < 1e-8  # the edit inside is met

        assert "window" in fields(client.post("/api/jobs", json={**edited, "warm_start": first_id,
                                                                 "window": {"t0": 0.5, "t1": 9.0}}))
        other_id, _ = solved(client, {**PENDULUM, "transcription": "hermite_simpson"})
        assert "warm_start" in fields(client.post("/api/jobs", json={**edited, "warm_start": other_id,
                                                                     "window": {"t0": 0.5, "t1": 1.5}}))
        assert "window" in fields(client.post("/api/jobs", json={**edited, "window": {"t0": 0.5, "t1": 1.5}}))


def test_a_transition_between_two_jobs_motions(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        near, _ = solved(client, {"kind": "jump", "model": "luxo", "target": {"x": 0.3}})
        far, _ = solved(client, {"kind": "jump", "model": "luxo", "target": {"x": 0.5}})
        spec = {"kind": "transition", "model": "luxo", "duration": 0.6, "steps": 30,
                "first": {"job": near, "leave": 0.85}, "second": {"job": far, "enter": 0.2}}
        job, motion = submitted(client, spec)
        assert job["spec"]["first"]["times"] and job["spec"]["second"]["coordinates"]  # the clips were copied in
        assert [s["time"] for s in motion["seams"]] == [0.85, 0.85 + 0.6]
        assert {g["name"] for g in motion["ghosts"]} == {"crossfade", "hermite"}
        v = motion["validity"]
        assert v["transition_torque_rms_Nm"] <= 0.7 * v["crossfade_torque_rms_Nm"]
        assert v["transition_torque_rms_Nm"] < v["hermite_torque_rms_Nm"]

        assert "first.leave" in fields(client.post("/api/jobs", json={**spec, "first": {"job": near, "leave": 5.0}}))
        pendulum, _ = solved(client, {**PENDULUM, "transcription": "hermite_simpson"})
        assert "first.coordinates" in fields(client.post("/api/jobs", json={**spec, "first": {"job": pendulum,
                                                                                             "leave": 0.5}}))
        assert "second.job" in fields(client.post("/api/jobs", json={**spec, "second": {"job": "nope", "enter": 0.2}}))


def test_the_examples_run_as_they_are(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        for name in ("spacetime_bspline_luxo.json", "transition_hops.json", "transition_walk_squat.json"):
            _, motion = solved(client, json.loads((EXAMPLES / name).read_text()))
            if name.startswith("transition"):
                v = motion["validity"]
                assert v["transition_unexplained_base_force_rms_N"] < 1e-3, name  # physical, and cheaper than
                assert v["transition_torque_rms_Nm"] < v["hermite_torque_rms_Nm"], name  # the smooth baseline
                assert v["transition_joint_limit_excess"] < 1e-6, name
            else:
                assert motion["control_points"] and motion["solver_state"]["transcription"] == "bspline"
                assert motion["validity"]["resimulated_flight_landing_error_m"] < 0.01

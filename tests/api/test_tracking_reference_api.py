"""A figure tracks another job's result: the tracking spec names the job, the server copies that
Motion's coordinates into the spec when it is submitted, and the figure follows them as it follows
the same samples typed in; a job that does not exist, or whose Motion has none of the figure's
coordinates, is a 422 at `objects.0.reference.job`."""

import json
from pathlib import Path

import httpx
import numpy as np
from support import wait_for_job

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

SWING = {"kind": "simulate", "model": "double_pendulum", "q0": {"shoulder": 1.0, "elbow": -0.5},
         "duration": 2.0, "dt": 0.001}


def tracking(reference: dict) -> dict:
    return {"kind": "tracking", "duration": 2.0, "objects": [
        {"type": "figure", "name": "arm", "model": "double_pendulum", "controller": "computed_torque",
         "q0": {"shoulder": 1.0, "elbow": -0.5}, "gains": {"kp": 400, "kd": 40}, "reference": reference}]}


def finished_motion(client: httpx.Client, spec: dict) -> tuple[dict, dict]:
    response = client.post("/api/jobs", json=spec)
    assert response.status_code == 202, response.text
    job = wait_for_job(client, response.json()["id"], timeout=180)
    assert job["status"] == "succeeded", job
    return job, client.get(f"/api/jobs/{job['id']}/result").json()


def test_a_figure_tracks_another_jobs_motion(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        swing_job, swing = finished_motion(client, SWING)
        by_id_job, by_id = finished_motion(client, tracking({"job": swing_job["id"]}))
        samples = {"times": swing["times"], "coordinates": {n: swing["coordinates"][n] for n in ("shoulder", "elbow")}}
        _, typed_in = finished_motion(client, tracking(samples))
    # the job keeps what it tracked: the other job's samples, copied in
    kept = by_id_job["spec"]["objects"][0]["reference"]
    assert kept["job"] == swing_job["id"] and kept["times"] == swing["times"]
    assert kept["coordinates"]["elbow"] == swing["coordinates"]["elbow"]
    # the same motion as the same samples typed in, and it follows the swing
    for name in ("shoulder", "elbow"):  # a tracking Motion names coordinates by object: arm.shoulder
        assert by_id["coordinates"][f"arm.{name}"] == typed_in["coordinates"][f"arm.{name}"]
        followed = np.interp(by_id["times"], swing["times"], swing["coordinates"][name])
        assert np.max(np.abs(np.asarray(by_id["coordinates"][f"arm.{name}"]) - followed)) < 1e-3


def test_a_reference_to_an_unusable_job_is_a_422_at_the_field(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        missing = client.post("/api/jobs", json=tracking({"job": "0" * 32}))
        particle_job, _ = finished_motion(client, {"kind": "particle", "steps": 40, "end": 1.0})
        foreign = client.post("/api/jobs", json=tracking({"job": particle_job["id"]}))
    assert missing.status_code == 422
    [detail] = missing.json()["detail"]
    assert detail["field"] == "objects.0.reference.job" and "no finished job" in detail["msg"]
    assert foreign.status_code == 422
    [detail] = foreign.json()["detail"]
    assert detail["field"] == "objects.0.reference.job"
    assert "has none of the coordinates of model 'double_pendulum'" in detail["msg"]


def test_a_spacetime_result_is_replayed_in_closed_loop_by_its_job_id(shared_server) -> None:
    """The acrobot's swing-up (spacetime) replayed by `controller: lqr`: the server copies the Motion's
    coordinates and its actuator's torques (the feed-forward) into the spec, and the replay ends upright."""
    swing_spec = json.loads((EXAMPLES / "spacetime_acrobot.json").read_text())
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        swing_job, swing = finished_motion(client, swing_spec)
        end = swing["times"][-1]
        spec = {"kind": "tracking", "duration": end + 1.0, "objects": [
            {"type": "figure", "name": "acrobot", "model": "acrobot", "controller": "lqr",
             "reference": {"job": swing_job["id"]}}]}
        job, replay = finished_motion(client, spec)
        bad = client.post("/api/jobs", json={**spec, "objects": [{**spec["objects"][0], "model": "humanoid"}]})
    kept = job["spec"]["objects"][0]["reference"]
    assert kept["torques"] == {"elbow_motor": swing["forces"]["elbow_motor"]}
    assert kept["coordinates"]["shoulder"] == swing["coordinates"]["shoulder"]
    assert abs(replay["coordinates"]["shoulder"][-1] - np.pi) < 0.05
    assert replay["validity"]["acrobot.open_loop.final_body_error_m"] > 0.5
    assert [g["name"] for g in replay["ghosts"]] == ["reference", "open_loop"]
    assert bad.status_code == 422  # the humanoid turns in 3D: quaternion coordinates, which lqr does not take
    [detail] = bad.json()["detail"]
    assert detail["field"] == "objects.0" and "ball or free joints" in detail["msg"]

"""simulate, inverse and hybrid jobs over a real server: submit, follow, fetch the Motion; 422s that
name the bad field for bad models and bad specs."""

import time

import httpx
import numpy as np

from physanim.models import load_model


def finished(client: httpx.Client, job_id: str, timeout: float = 120) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = client.get(f"/api/jobs/{job_id}").json()
        if job["status"] not in ("queued", "running"):
            return job
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} did not finish: {job}")


def run(client: httpx.Client, spec: dict) -> dict:
    response = client.post("/api/jobs", json=spec)
    assert response.status_code == 202, response.text
    job = finished(client, response.json()["id"])
    assert job["status"] == "succeeded", job
    motion = client.get(f"/api/jobs/{job['id']}/result").json()
    model = load_model(spec["model"]) if isinstance(spec["model"], str) else None
    if model is not None:  # the page draws every body from its geometry: names must line up
        assert [b["name"] for b in motion["model"]["bodies"]] == [b.name for b in model.bodies]
        assert set(motion["bodies"]) == {b.name for b in model.bodies}
    n = len(motion["times"])
    assert all(len(track["position"]) == n for track in motion["bodies"].values())
    assert all(len(series) == n for series in (*motion["coordinates"].values(), *motion["forces"].values()))
    return motion


def test_simulate_inverse_and_hybrid_jobs_return_motions(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        sim = run(client, {"kind": "simulate", "model": "double_pendulum", "q0": {"shoulder": 1.0}, "duration": 1.0,
                           "dt": 0.001, "output_every": 1,
                           "controls": {"times": [0, 1], "values": {"elbow_motor": [0.0, 1.0]}}})
        assert sim["solver"]["name"] == "rk4" and sim["solver"]["iterations"] == 1000
        assert sim["validity"]["energy_balance_error_relative"] < 1e-6
        job = client.get("/api/jobs", params={"limit": 1}).json()["data"][0]
        assert job["spec"]["model"] == "double_pendulum"  # a built-in is stored by its name
        assert job["progress"]["iteration"] == 1000

        inv = run(client, {"kind": "inverse", "model": "double_pendulum",
                           "trajectory": {"times": sim["times"], "values": sim["coordinates"]}})
        interior = slice(1, -1)
        np.testing.assert_allclose(inv["forces"]["elbow"][interior], sim["forces"]["elbow_motor"][interior],
                                   atol=1e-3)
        np.testing.assert_allclose(inv["forces"]["shoulder"][interior], 0.0, atol=1e-3)

        hyb = run(client, {"kind": "hybrid", "model": "double_pendulum", "times": sim["times"][::10],
                           "motion": {"shoulder": sim["coordinates"]["shoulder"][::10]},
                           "force": {"elbow": sim["forces"]["elbow_motor"][::10]}, "dt": 0.001, "output_every": 1})
        np.testing.assert_allclose(hyb["coordinates"]["elbow"], sim["coordinates"]["elbow"], atol=1e-4)
        assert hyb["validity"]["equations_of_motion_residual"] < 1e-9

        standing = run(client, {"kind": "inverse", "model": "biped",
                                "trajectory": {"times": [0, 0.5, 1], "values": {"base_y": [0.98] * 3}}})
        normal = sum(np.asarray(v) for k, v in standing["forces"].items() if k.endswith(":normal"))
        np.testing.assert_allclose(normal, 53.0 * 9.81, rtol=1e-9)


def _message(client: httpx.Client, spec: dict) -> tuple[list[str], str]:
    response = client.post("/api/jobs", json=spec)
    assert response.status_code == 422, response.text
    body = response.json()
    return [d["field"] for d in body["detail"]], body["message"]


def test_bad_models_and_specs_are_422s_naming_the_field(shared_server) -> None:
    bad_model = load_model("double_pendulum").model_dump(mode="json")
    bad_model["bodies"][1]["inertia"] = [1.0, -1.0, 1.0]
    orphan = load_model("acrobot").model_dump(mode="json")
    orphan["bodies"][1]["parent"] = "nobody"
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        fields, message = _message(client, {"kind": "simulate", "model": bad_model})
        assert fields == ["model.bodies.1.inertia"] and "model.bodies.1.inertia: the inertia is not positive" in message
        fields, message = _message(client, {"kind": "inverse", "model": orphan, "trajectory": {"times": [0, 1, 2]}})
        assert fields[0] == "model.bodies.1.parent" and "'nobody'" in message
        fields, message = _message(client, {"kind": "hybrid", "model": "teapot", "times": [0, 1]})
        assert fields == ["model"] and "'teapot'" in message and "double_pendulum" in message and "luxo" in message
        fields, message = _message(client, {"kind": "simulate", "model": "luxo", "q0": {"hip": 0.3}})
        assert fields == ["q0"] and "'hip'" in message and "knee" in message
        fields, message = _message(client, {"kind": "simulate", "duration": 500, "dt": 1e-6})
        assert fields == ["dt"] and "steps" in message
        fields, _ = _message(client, {"kind": "hybrid", "model": "humanoid", "times": [0, 1],
                                      "motion": {"root_wx": [0, 1]}})
        assert fields == ["motion"]

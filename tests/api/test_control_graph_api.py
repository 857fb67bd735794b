"""Control graphs through a real server: a preset runs as a job; bad graphs are 422s naming the field."""


import httpx
from support import read_events, wait_for_job

from physanim.control.graph.presets import preset


def test_bad_graphs_are_422s_that_name_the_field(shared_server) -> None:
    unknown = preset("raibert_hopper")
    unknown["states"][1]["transitions"][0]["to"] = "nowhere"
    malformed = preset("raibert_hopper")
    malformed["states"][2]["transitions"][0]["condition"] = "rate(leg) >= 0 and )"
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.post("/api/jobs", json={"kind": "control_graph", "graph": unknown})
        assert response.status_code == 422
        [detail] = response.json()["detail"]
        assert detail["field"] == "graph.states.1.transitions.0.to"
        assert "'nowhere' is not a state of this graph" in detail["msg"]
        response = client.post("/api/jobs", json={"kind": "control_graph", "graph": malformed})
        assert response.status_code == 422
        [detail] = response.json()["detail"]
        assert detail["field"] == "graph.states.2.transitions.0.condition"
        assert detail["msg"] == "unexpected token ')' at column 20"
        response = client.post("/api/jobs", json={"kind": "control_graph", "graph": "raibert_hopper",
                                                  "parameters": {"sped": 1.0}})
        assert response.status_code == 422 and "'sped' not a parameter" in response.json()["message"]


def test_a_hopper_job_returns_its_motion_and_state_sequence(shared_server) -> None:
    spec = {"kind": "control_graph", "graph": "raibert_hopper", "duration": 3.0, "q0": {"base_y": 0.8},
            "parameters": {"speed": 0.5}}
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        assert wait_for_job(client, job["id"], timeout=180)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
    graph = motion["graph"]
    assert len(graph["state_index"]) == len(motion["times"])
    assert {switch["target"] for switch in graph["switches"]} == set(graph["states"])
    assert motion["coordinates"]["base_x"][-1] > 0.5  # it hopped forward


def test_a_graph_is_tuned_by_a_tune_job(shared_server) -> None:
    spec = {"kind": "tune", "processes": 2, "cma": {"generations": 3, "population": 4},
            "graph": {"spec": {"graph": "raibert_hopper", "q0": {"base_y": 0.8}, "duration": 4.0,
                               "parameters": {"speed": 0.5, "placement_gain": 0.0}},
                      "parameters": [{"name": "placement_gain", "lower": 0.0, "upper": 0.3}],
                      "objective": [{"type": "speed", "coordinate": "base_x", "value": 0.5, "after": 1.5}]}}
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        events = read_events(f"{shared_server.url}/api/jobs/{job['id']}/events")
        assert wait_for_job(client, job["id"], timeout=180)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
        bad = client.post("/api/jobs", json={**spec, "graph": {**spec["graph"], "parameters": [
            {"name": "nope", "lower": 0.0, "upper": 1.0}]}})
    generations = [data for kind, data in events if kind == "progress"]
    assert [g["iteration"] for g in generations] == [1, 2, 3]  # one progress event per CMA-ES generation
    assert motion["kind"] == "tune" and motion["graph"]["states"]
    assert motion["solver"]["objective"] < motion["validity"]["initial_objective"]
    assert set(motion["solver_state"]["tuned"]) == {"placement_gain"}
    assert bad.status_code == 422 and bad.json()["detail"][0]["field"] == "graph.parameters"
    assert "'nope' is not a number of this control graph" in bad.json()["detail"][0]["msg"]

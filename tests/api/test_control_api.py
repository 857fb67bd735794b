"""Tracking, tuning and locomotion through the API of a real server: jobs, progress, results, and bad specs."""

import json
from pathlib import Path

import httpx
from support import read_events
from support import wait_for_job as wait_for

TRACK = {"kind": "tracking", "duration": 1.0, "gravity": 0.0, "objects": [
    {"type": "particle", "name": "p", "mass": 1.0, "servo": {"kp": 40, "kd": 12},
     "target": {"keyframes": [{"time": 0, "value": [0, 0, 0]}, {"time": 1, "value": [1, 0.5, 0]}]}}]}
SKILL = {"kind": "tune", "duration": 3.0, "processes": 2, "skill": {"velocities": [0.1]},
         "controller": {"amplitude": 0.4, "phase": [0.0, -0.8, -1.6, -2.4]},
         "cma": {"generations": 3, "population": 6, "seed": 1}}


def test_a_tracking_job_reports_its_error_over_time(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=TRACK).json()
        assert wait_for(client, job["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
        assert len(motion["forces"]["error:p"]) == len(motion["times"]) == 101
        assert motion["validity"]["p.max_error_m"] > motion["validity"]["p.final_error_m"]
        assert [h["name"] for h in motion["handles"]] == ["p.target.0", "p.target.1"]


def test_a_tune_job_reports_each_generation_and_its_skills_drive_a_locomotion_job(shared_server) -> None:
    """The tune job (a process pool inside the job's process) reports best and mean per generation; a
    locomotion job takes its skill table by warm_start, copied in when it is submitted (so a table that
    does not cover the script, or a job without one, is a 422 at once)."""
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=SKILL).json()
        events = read_events(f"{shared_server.url}/api/jobs/{job['id']}/events", timeout=180)
        progress = [d for k, d in events if k == "progress"]
        assert [p["iteration"] for p in progress] == [1, 2, 3]
        assert all("best" in p["message"] and "mean" in p["message"] for p in progress)
        assert events[-1][1]["status"] == "succeeded"
        state = client.get(f"/api/jobs/{job['id']}/result").json()["solver_state"]
        assert state["skills"]["move_forward"][0]["velocity"] == 0.1 and state["controller"]["type"] == "oscillator"
        run = client.post("/api/jobs", json={"kind": "locomotion", "warm_start": job["id"], "duration": 4.0,
                                             "script": [{"command": "move_forward", "velocity": 0.1,
                                                         "duration": 4.0}]}).json()
        assert run["spec"]["skills"]["move_forward"] == state["skills"]["move_forward"]
        assert wait_for(client, run["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
        outside = client.post("/api/jobs", json={"kind": "locomotion", "warm_start": job["id"], "duration": 4.0,
                                                 "script": [{"command": "move_forward", "velocity": 0.2,
                                                             "duration": 4.0}]})
        assert outside.status_code == 422 and "outside the range" in outside.json()["message"]
        assert outside.json()["detail"][0]["field"] == "script"
        no_table = client.post("/api/jobs", json={"kind": "locomotion", "warm_start": run["id"], "duration": 4.0,
                                                  "script": [{"command": "move_forward", "velocity": 0.1,
                                                              "duration": 4.0}]})
        assert no_table.status_code == 422 and no_table.json()["detail"][0]["field"] == "warm_start"
        assert "has no skill table" in no_table.json()["message"]


def test_the_tune_examples_run_as_they_are(shared_server) -> None:
    """examples/tune_biped_gains.json, tune_san_quadruped.json and tune_tracking_gains.json through the API: the
    tuned numbers and the tuned task's spec come back; the tuned tracking spec runs again as a tracking job."""
    examples = Path(__file__).resolve().parents[2] / "examples"
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        for name, kind in (("tune_biped_gains", "control_graph"), ("tune_san_quadruped", "san"),
                           ("tune_tracking_gains", "tracking")):
            spec = json.loads((examples / f"{name}.json").read_text())
            job = client.post("/api/jobs", json=spec).json()
            assert wait_for(client, job["id"], ("succeeded", "failed"), timeout=300)["status"] == "succeeded", name
            motion = client.get(f"/api/jobs/{job['id']}/result").json()
            tuned = motion["solver_state"]["tuned"]
            assert set(tuned) == {p["name"] for p in spec["task"]["parameters"]}
            assert motion["solver"]["objective"] < 0.1 * motion["validity"]["initial_objective"], name
            assert motion["solver_state"][kind]["kind"] == kind
        again = client.post("/api/jobs", json=motion_spec(client, job["id"], "tracking")).json()
        assert wait_for(client, again["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"


def motion_spec(client: httpx.Client, job: str, kind: str) -> dict:
    return client.get(f"/api/jobs/{job}/result").json()["solver_state"][kind]


BAD = [
    ({**TRACK, "objects": [{**TRACK["objects"][0], "mass": -1}]}, "objects.0.mass", "greater than 0"),
    ({**TRACK, "objects": [{**TRACK["objects"][0], "target": {"keyframes": [{"time": 0, "value": [1, 2]}]}}]},
     "objects.0.target", "[x, y, z]"),
    ({**TRACK, "coordination": [{"type": "formation", "leader": "nobody", "offsets": {}}]}, "coordination",
     "leader 'nobody'"),
    ({**TRACK, "objects": [{"type": "figure", "name": "arm", "model": "double_pendulum"}]}, "objects.0",
     "give joints or reference"),
    ({**TRACK, "objects": [{"type": "figure", "name": "arm", "model": "teapot"}]}, "objects.0.model",
     "no built-in model named 'teapot' and no stored one"),
    ({**TRACK, "dt": 1e-5, "duration": 100.0}, "dt", "steps"),
    ({"kind": "tune", "tune": [{"name": "speed"}]}, "tune.0.name", "amplitude"),
    ({"kind": "tune", "controller": {"amplitude": [0.1, 0.2]}}, "controller", "one value per joint"),
    ({"kind": "tune", "objective": [{"type": "reach"}]}, "objective.0", "needs a target"),
    ({"kind": "tune", "task": {"spec": {"kind": "tracking", **{k: v for k, v in TRACK.items() if k != "kind"}},
                               "parameters": [{"name": "p.stiffness", "lower": 1, "upper": 2}],
                               "objective": [{"type": "tracking"}]}},
     "task.parameters", "'p.stiffness' is not a number of this tracking scene; known: p.kp, p.kd"),
    ({"kind": "tune", "cma": {"generations": 0}}, "cma.generations", "greater than or equal to 1"),
    ({"kind": "locomotion", "script": [{"command": "move_forward", "velocity": 0.5, "duration": 2}]}, "script",
     "outside the range"),
    ({"kind": "locomotion", "seek": {"target": [1.0, float("nan")]}}, "seek.target.1", "finite"),
    ({"kind": "locomotion", "script": [{"command": "fly", "velocity": 0.1}]}, "script.0", "'fly'"),
]


def test_bad_specs_are_422s_naming_the_field(shared_server) -> None:
    """One server for all the cases (a server takes seconds to start)."""
    wrong = []
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        for spec, field, words in BAD:
            response = client.post("/api/jobs", content=json.dumps(spec),  # json.dumps writes NaN as NaN
                                   headers={"content-type": "application/json"})
            body = response.json()
            if response.status_code != 422 or field not in [d["field"] for d in body["detail"]] \
                    or words not in body["message"]:
                wrong.append((field, response.status_code, body))
    assert not wrong, wrong

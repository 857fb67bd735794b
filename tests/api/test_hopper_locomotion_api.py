"""The hopper's seek example through the API of a real server, as it is: it hops to the target and stops."""

import json
from pathlib import Path

import httpx
from support import wait_for_job as wait_for

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_the_hopper_seek_example_arrives_and_a_bad_speed_is_a_422(live_server) -> None:
    spec = json.loads((EXAMPLES / "locomotion_hopper_seek.json").read_text())
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        assert wait_for(client, job["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
        validity, seek = motion["validity"], spec["seek"]
        assert validity["arrived"] == 1.0 and validity["fell"] == 0.0
        assert validity["final_distance_to_target_m"] < seek["arrive_radius"]
        assert abs(motion["coordinates"]["base_x"][-1] - seek["target"]) < seek["arrive_radius"]
        assert motion["graph"]["states"][0] == "flight" and "commanded_velocity" in motion["forces"]
        fast = client.post("/api/jobs", json={**spec, "seek": {**seek, "velocity": 9.0}})
        assert fast.status_code == 422 and "less than or equal to 5" in fast.json()["message"]
        outside = client.post("/api/jobs", json={**spec, "seek": {**seek, "velocity": 3.0}})
        assert outside.status_code == 422 and outside.json()["detail"][0]["field"] == "seek"
        assert "outside the hopper's table" in outside.json()["message"]

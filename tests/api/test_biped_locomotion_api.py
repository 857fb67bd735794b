"""The biped's locomotion examples through the API of a real server, as they are: the seek walks to the target
and stops, the script's speeds are followed; a speed outside the table and a target behind it are 422s."""

import json
from pathlib import Path

import httpx
import numpy as np
from support import wait_for_job as wait_for

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_the_biped_examples_walk_and_bad_specs_are_422s(live_server) -> None:
    seek_spec = json.loads((EXAMPLES / "locomotion_biped_seek.json").read_text())
    script_spec = json.loads((EXAMPLES / "locomotion_biped_script.json").read_text())
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        seek_job, script_job = (client.post("/api/jobs", json=spec).json() for spec in (seek_spec, script_spec))
        for job in (seek_job, script_job):
            assert wait_for(client, job["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{seek_job['id']}/result").json()
        validity, seek = motion["validity"], seek_spec["seek"]
        assert validity["arrived"] == 1.0 and validity["fell"] == 0.0
        assert validity["final_distance_to_target_m"] < seek["arrive_radius"]
        assert abs(motion["coordinates"]["base_x"][-1] - seek["target"]) < seek["arrive_radius"]
        assert motion["graph"]["states"][0] == "state0" and "commanded_velocity" in motion["forces"]
        motion = client.get(f"/api/jobs/{script_job['id']}/result").json()
        assert motion["validity"]["move_forward_speed_error_max"] < 0.1
        assert motion["validity"]["rest_speed_max_mps"] < 0.05
        t, x = np.array(motion["times"]), np.array(motion["coordinates"]["base_x"])
        assert abs(np.interp(20.0, t, x) - np.interp(15.0, t, x) - 5.0) < 0.5  # 1 m/s over 15-20 s

        fast = client.post("/api/jobs", json={**seek_spec, "seek": {**seek, "velocity": 1.5}})
        assert fast.status_code == 422 and fast.json()["detail"][0]["field"] == "seek"
        assert "outside the biped's table" in fast.json()["message"]
        behind = client.post("/api/jobs", json={**seek_spec, "seek": {**seek, "target": -1.0}})
        assert behind.status_code == 422 and "forward only" in behind.json()["message"]
        unknown = client.post("/api/jobs", json={**script_spec, "creature": "centaur"})
        assert unknown.status_code == 422 and unknown.json()["detail"][0]["field"] == "creature"

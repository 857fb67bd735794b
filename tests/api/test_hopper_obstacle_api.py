"""The hopper's obstacle example through the API of a real server, as it is: it leaps the box (clearance above
0, the box a scene body of the Motion) and arrives; a box too tall for its thrust is a 422 naming the field."""

import json
from pathlib import Path

import httpx
from support import wait_for_job as wait_for

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_the_hopper_obstacle_example_clears_the_box_and_a_too_tall_box_is_a_422(live_server) -> None:
    spec = json.loads((EXAMPLES / "locomotion_hopper_obstacle.json").read_text())
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        assert wait_for(client, job["id"], ("succeeded", "failed"), timeout=120)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
        validity = motion["validity"]
        assert validity["obstacle_1_clearance_m"] > 0.0 and validity["arrived"] == 1.0 and validity["leaps"] >= 1
        assert "obstacle_1" in motion["bodies"]
        box = next(b for b in motion["model"]["bodies"] if b["name"] == "obstacle_1")["geometry"][0]
        assert box["type"] == "box" and box["size"][:2] == [spec["obstacles"][0]["width"],
                                                            spec["obstacles"][0]["height"]]
        tall = client.post("/api/jobs", json={**spec, "obstacles": [{**spec["obstacles"][0], "height": 0.7}]})
        assert tall.status_code == 422 and "obstacles.0.height" in tall.json()["message"]

"""The 3D humanoid's run through a real server: examples/control_graph_humanoid_run.json (20 s from a flying start)
runs as a job as it is; the Motion says it ran (no fall, forward at about its command, with flights: times when
neither foot's points carry any load)."""

import json

import httpx
import numpy as np
from scipy.spatial.transform import Rotation
from support import REPO, wait_for_job


def test_the_humanoid_run_example_runs_as_a_job(shared_server) -> None:
    spec = json.loads((REPO / "examples" / "control_graph_humanoid_run.json").read_text())
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        assert wait_for_job(client, job["id"], timeout=300)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
    c, times = motion["coordinates"], np.asarray(motion["times"])
    assert min(c["root_y"]) > 0.7, "it fell"
    quaternion = np.column_stack([c["root_qx"], c["root_qy"], c["root_qz"], c["root_qw"]])
    _, pitch, roll = Rotation.from_quat(quaternion).as_euler("YZX").T
    assert np.abs(pitch).max() < 0.7 and np.abs(roll).max() < 0.7, "the pelvis tipped over"
    late = times >= 10.0
    speed = (c["root_x"][-1] - np.asarray(c["root_x"])[late][0]) / (times[-1] - times[late][0])
    command = spec["parameters"]["speed"]
    assert abs(speed - command) < 0.1 * command, f"{speed:.2f} m/s for {command} m/s"
    normal = {side: sum(np.asarray(v) for k, v in motion["forces"].items()
                        if k.endswith(":normal") and f"_{side}_" in k) for side in "lr"}
    airborne = (normal["l"] < 1.0) & (normal["r"] < 1.0)
    assert airborne[late].mean() > 0.2, "no flights: it walks"
    assert "flight_r" in motion["graph"]["states"] and "thrust_l" in motion["graph"]["states"]

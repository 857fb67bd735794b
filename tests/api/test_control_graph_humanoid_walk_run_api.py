"""The 3D humanoid's walk-to-run through a real server: examples/control_graph_humanoid_walk_run.json (24 s: walking
at 0.6 m/s, the command ramping up from 8 s to 3 m/s) runs as a job as it is; the Motion says it walked, then ran
(no fall, slow and always on a foot before the command rose, fast with flights at the end), and its graph record
shows the walk's states, then the run's."""

import json

import httpx
import numpy as np
from scipy.spatial.transform import Rotation
from support import REPO, wait_for_job


def test_the_humanoid_walk_run_example_walks_then_runs_as_a_job(shared_server) -> None:
    spec = json.loads((REPO / "examples" / "control_graph_humanoid_walk_run.json").read_text())
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        assert wait_for_job(client, job["id"], timeout=300)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
    c, times = motion["coordinates"], np.asarray(motion["times"])
    assert min(c["root_y"]) > 0.7, "it fell"
    quaternion = np.column_stack([c["root_qx"], c["root_qy"], c["root_qz"], c["root_qw"]])
    _, pitch, roll = Rotation.from_quat(quaternion).as_euler("YZX").T
    assert np.abs(pitch).max() < 0.7 and np.abs(roll).max() < 0.7, "the pelvis tipped over"
    x = np.asarray(c["root_x"])
    walking, running = (times >= 3.0) & (times <= 8.0), times >= 16.0
    walked = (x[walking][-1] - x[walking][0]) / (times[walking][-1] - times[walking][0])
    ran = (x[running][-1] - x[running][0]) / (times[running][-1] - times[running][0])
    p = spec["parameters"]
    assert abs(walked - p["walk_speed"]) < 0.1 * p["walk_speed"], f"walked {walked:.2f} m/s"
    assert abs(ran - p["speed"]) < 0.1 * p["speed"], f"ran {ran:.2f} m/s for {p['speed']} m/s"
    normal = {side: sum(np.asarray(v) for k, v in motion["forces"].items()
                        if k.endswith(":normal") and f"_{side}_" in k) for side in "lr"}
    airborne = (normal["l"] < 1.0) & (normal["r"] < 1.0)
    assert not airborne[walking].any(), "a flight while walking"
    assert airborne[running].mean() > 0.2, "no flights at the end: it does not run"
    graph = motion["graph"]
    sequence = [graph["states"][k] for k in graph["state_index"]]
    assert sequence[0] == "state0" and sequence[-1] in {f"{a}_{s}" for a in ("flight", "stance", "thrust")
                                                         for s in "lr"}
    first = next(s for s in graph["switches"] if s["target"].startswith("accel_"))
    assert first["source"].startswith("state") and first["time"] >= p["change_at"]

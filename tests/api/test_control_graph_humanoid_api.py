"""The 3D humanoid's walk through a real server: examples/control_graph_humanoid_walk.json (20 s, a 100 N push from
the side, a 90 degree turn at 10 s) runs as a job as it is; a 3D law on the planar biped is a 422 naming the law."""

import json

import httpx
import numpy as np
from scipy.spatial.transform import Rotation
from support import REPO, wait_for_job

from physanim.control.graph.presets import preset


def test_the_humanoid_walk_example_runs_as_a_job(shared_server) -> None:
    spec = json.loads((REPO / "examples" / "control_graph_humanoid_walk.json").read_text())
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json=spec).json()
        assert wait_for_job(client, job["id"], timeout=300)["status"] == "succeeded"
        motion = client.get(f"/api/jobs/{job['id']}/result").json()
    c = motion["coordinates"]
    assert min(c["root_y"]) > 0.75, "it fell"
    quaternion = np.column_stack([c["root_qx"], c["root_qy"], c["root_qz"], c["root_qw"]])
    yaw = np.unwrap(Rotation.from_quat(quaternion).as_euler("YZX")[:, 0])
    assert abs(np.degrees(yaw[-200:].mean()) - 90.0) < 10.0, "it did not turn to its commanded heading"
    assert c["root_x"][-1] > 5.0 and c["root_z"][-1] < -2.0, "it walked forward, then toward -z after the turn"
    assert motion["graph"]["states"] == ["state0", "state1", "state2", "state3"]


def test_a_3d_law_on_a_planar_model_is_a_422_naming_the_law(shared_server) -> None:
    graph = preset("simbicon_walk")
    graph["states"][0]["laws"].append({"type": "ball_pd", "joint": "hip_l"})
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.post("/api/jobs", json={"kind": "control_graph", "model": "biped", "graph": graph})
    assert response.status_code == 422
    [detail] = response.json()["detail"]
    assert detail["field"] == "graph.states.0.laws.6"
    assert "a ball_pd law needs a 3D model" in detail["msg"]

"""POST /api/models over a real server: import MJCF and URDF, list and serve the stored model, simulate it by
name; bad files are 4xx naming what is wrong and store nothing."""

from importlib import metadata
from pathlib import Path

import httpx
import pytest
from test_dynamics_tasks_api import finished

# a z-up two-link arm with a motor, as someone else would write it: classes, euler angles, fromto capsules
ARM = """<mujoco model="arm">
  <default><joint damping="0.1"/><geom type="capsule" size="0.03"/></default>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="upper" pos="0 0 1.5" euler="0 10 0">
      <joint name="shoulder" type="hinge" axis="0 1 0" range="-90 90"/>
      <geom fromto="0 0 0 0 0 -0.5" mass="1"/>
      <body name="lower" pos="0 0 -0.5">
        <joint name="elbow" type="hinge" axis="0 1 0"/>
        <geom fromto="0 0 0 0 0 -0.5" mass="0.5"/>
        <site name="tip" pos="0 0 -0.5"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor name="shoulder_motor" joint="shoulder" gear="2" ctrlrange="-5 5"/></actuator>
</mujoco>
"""


def _names(client: httpx.Client) -> list[str]:
    return [m["name"] for m in client.get("/api/models").json()]


def test_an_imported_model_is_listed_served_and_simulated_by_name(live_server) -> None:
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        before = client.get("/api/models").json()
        assert not any(m["stored"] for m in before)
        response = client.post("/api/models", json={"format": "mjcf", "text": ARM, "name": "my_arm"})
        assert response.status_code == 201, response.text
        imported = response.json()
        assert imported["model"]["name"] == "my_arm" and imported["model"]["gravity"] == [0.0, -9.81, 0.0]
        assert any("sites" in w for w in imported["warnings"])
        listed = {m["name"]: m for m in client.get("/api/models").json()}
        assert listed["my_arm"]["stored"] is True and listed["my_arm"]["dofs"] == 2
        assert listed["humanoid"]["stored"] is False
        assert client.get("/api/models/my_arm").json() == imported["model"]
        assert client.get("/api/models/my_arm/mjcf").status_code == 200

        spec = {"kind": "simulate", "model": "my_arm", "q0": {"shoulder": 0.5}, "duration": 0.2, "dt": 0.001,
                "contact": False, "controls": {"times": [0, 0.2], "values": {"shoulder_motor": [1.0, 1.0]}}}
        job = client.post("/api/jobs", json=spec)
        assert job.status_code == 202, job.text
        done = finished(client, job.json()["id"])
        assert done["status"] == "succeeded", done
        motion = client.get(f"/api/jobs/{done['id']}/result").json()
        assert set(motion["coordinates"]) == {"shoulder", "elbow"}
        assert client.get(f"/api/jobs/{done['id']}").json()["spec"]["model"]["name"] == "my_arm"  # stored inline

        again = client.post("/api/models", json={"format": "mjcf", "text": ARM, "name": "my_arm"})
        assert again.status_code == 409 and "my_arm" in again.json()["detail"]


def _ur5() -> str:
    found = [f for f in metadata.distribution("example-robot-data").files or [] if f.name == "ur5_robot.urdf"]
    if not found:
        pytest.skip("example-robot-data has no ur5_robot.urdf")
    return Path(str(found[0].locate())).read_text()


def test_a_urdf_is_imported_with_its_meshes_said_to_be_missing(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        response = client.post("/api/models", json={"format": "urdf", "text": _ur5(),
                                                    "contacts": {"wrist_3_link": [[0, 0.1, 0]]}})
        assert response.status_code == 201, response.text
        body = response.json()
        assert body["model"]["name"] == "ur5" and len(body["model"]["actuators"]) == 6
        assert any("not shown" in w for w in body["warnings"])
        assert "ur5" in _names(client)


def test_bad_files_name_what_is_wrong_and_store_nothing(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        before = client.get("/api/models").json()
        truncated = client.post("/api/models", json={"format": "mjcf", "text": ARM[:300]})
        assert truncated.status_code == 422 and "line" in truncated.json()["message"], truncated.text
        twisted = client.post("/api/models", json={"format": "mjcf", "text": ARM.replace('"hinge"', '"twist"', 1)})
        assert twisted.status_code == 422
        assert "twist" in twisted.json()["message"] and "Element 'joint'" in twisted.json()["message"]
        urdf = client.post("/api/models", json={"format": "urdf", "text": _ur5().replace('"revolute"', '"spin"', 1)})
        assert urdf.status_code == 422 and "shoulder_pan_joint" in urdf.json()["message"], urdf.text
        huge = client.post("/api/models", json={"format": "mjcf", "text": ARM + " " * (2 * 1024 * 1024)})
        assert huge.status_code == 413 and "bytes" in huge.json()["detail"]
        unknown_body = client.post("/api/models", json={"format": "mjcf", "text": ARM,
                                                        "contacts": {"nobody": [[0, 0, 0]]}})
        assert unknown_body.status_code == 422 and "nobody" in unknown_body.json()["message"]
        builtin = client.post("/api/models", json={"format": "mjcf", "text": ARM, "name": "humanoid"})
        assert builtin.status_code == 409
        assert client.get("/api/models").json() == before
        assert client.get("/api/models/arm").status_code == 404


def test_an_uploaded_file_is_imported_as_its_text_is(shared_server) -> None:
    """POST /api/models/file: the same import from a form with the file (format from its suffix)."""
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        before = client.get("/api/models").json()
        bad = client.post("/api/models/file", files={"file": ("arm.xml", ARM[:300].encode(), "application/xml")})
        assert bad.status_code == 422 and "line" in bad.json()["message"], bad.text
        assert bad.json()["detail"][0]["loc"][-1] == "file"
        binary = client.post("/api/models/file", files={"file": ("arm.xml", b"\xff\xfe<mujoco/>", "application/xml")})
        assert binary.status_code == 422 and "UTF-8" in binary.json()["message"]
        huge = client.post("/api/models/file", files={"file": ("arm.xml", (ARM + " " * (2 << 20)).encode())})
        assert huge.status_code == 413
        contacts = client.post("/api/models/file", files={"file": ("arm.xml", ARM.encode())},
                               data={"contacts": "[1, 2"})
        assert contacts.status_code == 422 and "contacts must be JSON" in contacts.json()["message"]
        assert client.get("/api/models").json() == before  # nothing stored by a refused upload

        done = client.post("/api/models/file", files={"file": ("arm.xml", ARM.encode(), "application/xml")},
                           data={"name": "uploaded_arm", "contacts": '{"lower": [[0, 0, -0.5]]}'})
        assert done.status_code == 201, done.text
        model = done.json()["model"]
        assert model["name"] == "uploaded_arm" and [c["name"] for b in model["bodies"] for c in b["contacts"]]
        by_text = client.post("/api/models", json={"format": "mjcf", "text": ARM, "name": "typed_arm",
                                                   "contacts": {"lower": [[0, 0, -0.5]]}}).json()["model"]
        assert {**model, "name": "typed_arm"} == by_text


def test_a_control_graph_runs_on_a_stored_model_by_name(shared_server) -> None:
    """The biped exported to MJCF and imported under another name walks under the SIMBICON graph as the
    built-in does: the graph's names are checked against the stored model, which the job carries inline."""
    from physanim.models import load_model, to_mjcf

    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        stored = client.post("/api/models", json={"format": "mjcf", "text": to_mjcf(load_model("biped")),
                                                  "name": "biped_copy"})
        assert stored.status_code == 201, stored.text
        ground = load_model("biped").ground.model_dump()  # physanim's soft ground is not MJCF's: given to both
        spec = {"kind": "control_graph", "graph": "simbicon_walk", "q0": {"base_y": 0.975}, "v0": {"base_x": 0.3},
                "duration": 1.0, "dt": 0.001, "ground": ground}
        jobs = [client.post("/api/jobs", json={**spec, "model": name}) for name in ("biped", "biped_copy")]
        assert all(j.status_code == 202 for j in jobs), [j.text for j in jobs]
        done = [finished(client, j.json()["id"]) for j in jobs]
        assert [d["status"] for d in done] == ["succeeded", "succeeded"], done
        assert client.get(f"/api/jobs/{done[1]['id']}").json()["spec"]["model"]["name"] == "biped_copy"
        walked = [client.get(f"/api/jobs/{d['id']}/result").json()["coordinates"]["base_x"][-1] for d in done]
        assert abs(walked[0] - walked[1]) < 1e-3, walked  # the same walk to 0.1 mm: the round trip's inertias
        # differ in the 16th digit, and a second of heel strikes amplifies that
        typo = client.post("/api/jobs", json={**spec, "model": "biped_copy", "graph": {
            **client.get("/api/graphs/simbicon_walk").json()["graph"], "initial": "nowhere"}})
        assert typo.status_code == 422


def test_a_tracking_figure_takes_a_stored_model_by_name(shared_server) -> None:
    """A figure of a tracking scene may name an imported model; the job carries it inline and tracks as the
    built-in it came from does (no contact: the ground does not matter), while a built-in stays a name."""
    import json

    from physanim.models import load_model, to_mjcf

    spec = json.loads((Path(__file__).resolve().parents[2] / "examples" / "tracking_reference.json").read_text())
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        stored = client.post("/api/models", json={"format": "mjcf", "text": to_mjcf(load_model("double_pendulum")),
                                                  "name": "pendulum_copy"})
        assert stored.status_code == 201, stored.text
        copy = {**spec, "objects": [{**spec["objects"][0], "model": "pendulum_copy"}]}
        jobs = [client.post("/api/jobs", json=s).json()["id"] for s in (spec, copy)]
        done = [finished(client, j) for j in jobs]
        assert [d["status"] for d in done] == ["succeeded", "succeeded"], done
        specs = [client.get(f"/api/jobs/{j}").json()["spec"]["objects"][0]["model"] for j in jobs]
        assert specs[0] == "double_pendulum" and specs[1]["name"] == "pendulum_copy"
        ends = [client.get(f"/api/jobs/{j}/result").json()["coordinates"] for j in jobs]
        assert max(abs(ends[0][n][-1] - ends[1][n][-1]) for n in ("arm.shoulder", "arm.elbow")) < 1e-9

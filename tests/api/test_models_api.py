"""GET /api/models, /api/models/{name}, /api/models/{name}/coordinates and /api/models/{name}/mjcf over a real
server."""

from xml.etree import ElementTree as ET

import httpx
import mujoco
import numpy as np

from physanim.models import Model, list_models, load_model


def test_models_are_listed_served_and_exported(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        listed = client.get("/api/models")
        assert listed.status_code == 200
        summaries = {m["name"]: m for m in listed.json()}
        assert sorted(summaries) == list_models()
        for name, summary in summaries.items():
            model = load_model(name)
            assert summary == {"name": name, "description": model.description, "planar": model.planar,
                               "bodies": len(model.bodies), "dofs": model.nv, "coordinates": model.nq,
                               "actuators": model.nu, "stored": False}
        assert summaries["humanoid"]["planar"] is False and summaries["humanoid"]["dofs"] == 27

        served = client.get("/api/models/luxo")
        assert served.status_code == 200
        assert Model.model_validate(served.json()) == load_model("luxo")
        assert {c["name"] for c in served.json()["bodies"][0]["contacts"]} == {"heel", "toe"}

        mjcf = client.get("/api/models/double_pendulum/mjcf")
        assert mjcf.status_code == 200 and mjcf.headers["content-type"].startswith("application/xml")
        root = ET.fromstring(mjcf.text)
        assert root.tag == "mujoco" and len(root.findall(".//body")) == len(load_model("double_pendulum").bodies)
        # MuJoCo reads it, with the same masses
        m = mujoco.MjModel.from_xml_string(mjcf.text)
        assert np.isclose(m.body_mass.sum(), sum(b.mass for b in load_model("double_pendulum").bodies))


def test_an_unknown_model_is_a_404_naming_it(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        for path in ("/api/models/teapot", "/api/models/teapot/mjcf", "/api/models/teapot/coordinates"):
            response = client.get(path)
            assert response.status_code == 404
            detail = response.json()["detail"]
            assert "'teapot'" in detail and "pendulum" in detail


def test_every_model_declares_its_coordinates_in_order_with_kind_unit_and_range(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        for name in list_models():
            model = load_model(name)
            declared = client.get(f"/api/models/{name}/coordinates")
            assert declared.status_code == 200
            body = declared.json()
            assert [c["name"] for c in body["coordinates"]] == model.coordinate_names()
            assert [c["name"] for c in body["velocities"]] == model.velocity_names()
            neutral = model.neutral_configuration()
            assert [c["neutral"] for c in body["coordinates"]] == list(neutral)
            for c in body["coordinates"] + body["velocities"]:
                assert c["lower"] < c["upper"] and c["lower"] <= c["neutral"] <= c["upper"]
            joints = {b.joint_name: b.joint for b in model.bodies}
            for c in body["coordinates"]:
                joint = joints[c["joint"]]
                if c["limited"]:  # a hinge's or slide's own limits, exactly
                    assert (c["lower"], c["upper"]) == (joint.lower, joint.upper)
                    assert c["kind"] == ("angle" if joint.type == "revolute" else "length")

        humanoid = client.get("/api/models/humanoid/coordinates").json()
        q = {c["name"]: c for c in humanoid["coordinates"]}
        v = {c["name"]: c for c in humanoid["velocities"]}
        assert (q["root_qw"]["kind"], q["root_qw"]["unit"], q["root_qw"]["neutral"]) == ("quaternion", "", 1.0)
        assert (q["root_y"]["kind"], q["root_y"]["unit"], q["hip_l_qz"]["joint"]) == ("length", "m", "hip_l")
        assert (q["knee_l"]["lower"], q["knee_l"]["upper"], q["knee_l"]["limited"]) == (-2.6, 0.0, True)
        assert (v["root_wx"]["kind"], v["root_wx"]["unit"], v["root_vx"]["unit"]) == ("angle", "rad/s", "m/s")
        assert len(humanoid["coordinates"]) == 7 + 5 * 4 + 6 and len(humanoid["velocities"]) == 27

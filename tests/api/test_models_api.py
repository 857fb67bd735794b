"""GET /api/models, /api/models/{name} and /api/models/{name}/mjcf over a real server."""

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
        for path in ("/api/models/teapot", "/api/models/teapot/mjcf"):
            response = client.get(path)
            assert response.status_code == 404
            detail = response.json()["detail"]
            assert "'teapot'" in detail and "pendulum" in detail

"""GET /api/graphs and /api/graphs/{name} over a real server: the presets, listed and served inline."""

import httpx

from physanim.control.graph.presets import INITIAL_STATES, PRESETS, preset
from physanim.control.graph.scenario import parameter_vector
from physanim.tasks.control_graph import ControlGraphSpec


def test_presets_are_listed_and_served_inline(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        listed = client.get("/api/graphs")
        assert listed.status_code == 200
        summaries = {g["name"]: g for g in listed.json()}
        assert list(summaries) == list(PRESETS)  # every preset, in the order the spec's description names them
        assert summaries["raibert_hopper"] == {"name": "raibert_hopper", "model": "raibert_hopper", "states": 5}
        assert summaries["simbicon_walk"] == {"name": "simbicon_walk", "model": "biped", "states": 4}
        for name, (model, _) in PRESETS.items():
            served = client.get(f"/api/graphs/{name}")
            assert served.status_code == 200
            body = served.json()
            start = INITIAL_STATES[name]
            assert body == {"name": name, "model": model, "graph": preset(name), "q0": start["q0"],
                            "v0": start.get("v0")}
            assert summaries[name]["states"] == len(body["graph"]["states"])


def test_a_served_graph_sent_back_inline_is_the_preset(shared_server) -> None:
    """What the studio does before an edit: `"graph": name` becomes the served data, with its model."""
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        body = client.get("/api/graphs/simbicon_walk").json()
    by_name = ControlGraphSpec.model_validate({"kind": "control_graph", "graph": "simbicon_walk"})
    inline = ControlGraphSpec.model_validate({"kind": "control_graph", "graph": body["graph"], "model": body["model"],
                                              "q0": body["q0"], "v0": body["v0"]})
    assert inline.graph == by_name.graph and inline.model == by_name.model
    assert (inline.q0, inline.v0) == (by_name.q0, by_name.v0)  # the start the preset is written for
    assert parameter_vector(inline)[0] == parameter_vector(by_name)[0]


def test_an_unknown_preset_is_a_404_naming_it_and_the_known_ones(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.get("/api/graphs/moonwalk")
    assert response.status_code == 404
    detail = response.json()["detail"]
    assert "'moonwalk'" in detail and all(name in detail for name in PRESETS)

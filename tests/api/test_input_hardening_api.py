"""Input that answered 500 (issue 20's findings) is a 4xx naming the field, over a real server; the server
keeps serving after each."""

import json

import httpx
from support import wait_for_job


def _error(response: httpx.Response, status: int = 422) -> str:
    assert response.status_code == status, response.text
    return response.json()["message"]


def test_an_offset_past_any_integer_is_a_422_at_offset(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        message = _error(client.get("/api/jobs", params={"limit": 22, "offset": 870949070671660711936}))
        assert "offset" in message
        assert client.get("/api/jobs", params={"offset": 10**9}).status_code == 200  # the largest allowed


def test_a_step_of_5e_324_s_is_a_422_at_dt_not_an_overflow(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        hybrid = {"kind": "hybrid", "model": "double_pendulum", "times": [0, 1, 2], "motion": {"shoulder": [0, 0.5, 0]},
                  "dt": 5e-324}
        assert "dt: 2 s in steps of" in _error(client.post("/api/jobs", json=hybrid))
        assert "infinitely many steps" in _error(client.post("/api/jobs", json=hybrid))
        simulate = {"kind": "simulate", "model": "pendulum", "duration": 1.0, "dt": 5e-324}
        assert "dt:" in _error(client.post("/api/jobs", json=simulate))
        assert client.get("/api/health").status_code == 200


def test_a_condition_nested_past_the_stack_is_a_422_naming_it(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        graph = client.get("/api/graphs/simbicon_walk").json()["graph"]
        state = graph["states"][0]
        deep = {**state, "transitions": [{**state["transitions"][0], "condition": "-" * 495 + "1 > 0"}]}
        spec = {"kind": "control_graph", "model": "biped", "graph": {**graph, "states": [deep, *graph["states"][1:]]},
                "duration": 1.0}
        message = _error(client.post("/api/jobs", json=spec))
        assert "graph.states.0.transitions.0.condition" in message and "nests too deeply" in message


def test_a_last_event_id_that_is_no_ascii_number_streams_from_the_start(shared_server) -> None:
    """'²' is a digit to str.isdigit but not to int(): it answered 500."""
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        job = client.post("/api/jobs", json={"kind": "particle", "steps": 40}).json()
        wait_for_job(client, job["id"], ("succeeded",))
        for header in ("²".encode(), b"99999999999999999999999999", b"-3"):
            with client.stream("GET", f"/api/jobs/{job['id']}/events", headers={"Last-Event-ID": header}) as r:
                assert r.status_code == 200
                lines = [line for line in r.iter_lines() if line.startswith("data: ")]
            assert json.loads(lines[-1].removeprefix("data: "))["status"] == "succeeded"


def test_a_job_id_holding_a_nul_is_a_404_and_a_warm_start_holding_one_a_422(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        for path in ("/api/jobs/ab%00cd", "/api/jobs/ab%00cd/result", "/api/jobs/ab%00cd/events"):
            assert client.get(path).status_code == 404, path
        assert client.post("/api/jobs/ab%00cd/cancel").status_code == 404
        spec = {"kind": "jump", "model": "luxo", "target": {"x": 0.3}, "warm_start": "ab\x00cd"}
        message = _error(client.post("/api/jobs", json=spec))
        assert message.startswith("warm_start:") and "is not a job id" in message


def test_a_huge_bad_value_is_not_echoed_back_whole(shared_server) -> None:
    """A 1 MB string in a bad field came back twice (message and detail): now its first 80 characters."""
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        response = client.post("/api/jobs", json={"kind": "particle", "mass": "a" * 1_000_000})
        message = _error(response)
        assert message.startswith("mass: must be a valid number") and "(1000000 characters)" in message
        assert len(response.content) < 2_000
        short = _error(client.post("/api/jobs", json={"kind": "particle", "mass": -1}))
        assert short == "mass: must be greater than 0 (got -1)"


def test_a_body_over_the_size_limit_is_a_413_before_it_is_read(server_factory, tmp_path) -> None:
    """Declared (Content-Length) or streamed (chunked), a body past PHYSANIM_MAX_BODY_BYTES is refused with a
    sentence; a spec under it is taken, and the server keeps serving."""
    server = server_factory(tmp_path / "small", PHYSANIM_MAX_BODY_BYTES="65536")
    big = json.dumps({"kind": "particle", "steps": 40, "end": 1.0, "padding": "x" * 100_000}).encode()

    def chunks():  # noqa: ANN202 (a generator body: httpx sends it chunked, without a Content-Length)
        for k in range(0, len(big), 8192):
            yield big[k:k + 8192]

    with httpx.Client(base_url=server.url, timeout=30) as client:
        declared = client.post("/api/jobs", content=big, headers={"content-type": "application/json"})
        streamed = client.post("/api/jobs", content=chunks(), headers={"content-type": "application/json"})
        fine = client.post("/api/jobs", json={"kind": "particle", "steps": 40, "end": 1.0})
        health = client.get("/api/health")
    for response in (declared, streamed):
        assert response.status_code == 413, response.text
        assert "over 65,536 bytes" in response.json()["detail"]
    assert "transfer-encoding" not in declared.request.headers and "transfer-encoding" in streamed.request.headers
    assert fine.status_code == 202 and health.status_code == 200
    assert len(big) > 65536


def test_a_result_too_large_to_send_is_a_422_at_output_every_before_it_runs(shared_server) -> None:
    """20 s of the humanoid at 0.1 ms with every step kept made a 445 MB result (3.9 GB in the job's process)."""
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        before = client.get("/api/jobs").json()["count"]
        spec = {"kind": "simulate", "model": "humanoid", "duration": 20.0, "dt": 1e-4, "output_every": 1,
                "q0": {"root_y": 1.5}}
        message = _error(client.post("/api/jobs", json=spec))
        assert message.startswith("output_every: keeps 200002 samples") and "use output_every 8 or more" in message
        fits = client.post("/api/jobs", json={**spec, "output_every": 8})  # what it says fits is taken
        assert fits.status_code == 202 and client.get("/api/jobs").json()["count"] == before + 1
        client.post(f"/api/jobs/{fits.json()['id']}/cancel")  # (not run through: 200 000 humanoid steps)


def test_a_number_or_string_where_a_boolean_goes_is_a_422_naming_the_field(shared_server) -> None:
    """The contract says boolean: 0 or "yes" for `contact` is refused at it (pydantic's lax mode would take them as
    false and true; schemathesis found a 0 accepted), as true is refused where a number goes; true itself runs."""
    base = {"kind": "simulate", "model": "pendulum", "duration": 0.1}
    with httpx.Client(base_url=shared_server.url, timeout=30) as client:
        for value in (0, 1, "yes", "false"):
            response = client.post("/api/jobs", json={**base, "contact": value})
            assert "contact" in _error(response) and "boolean" in response.text, (value, response.text)
        assert "duration" in _error(client.post("/api/jobs", json={**base, "duration": True}))
        job = client.post("/api/jobs", json={**base, "contact": False}).json()
        assert wait_for_job(client, job["id"])["status"] == "succeeded"

"""Control-point spacetime over a live server: a bspline solve with its control points, a window
re-solve that leaves the rest of the motion as it was, transitions between jobs' motions and the
examples as they are (the transitions' seams continuous, physical, cheaper than the baselines, a
standing foot held: read off the Motion each example's job returns, so each example is solved once in
the suite); bad windows and clips are 422s at their field."""

import json
from pathlib import Path

import httpx
import numpy as np
import pytest
from support import wait_for_job

from physanim import tasks
from physanim.spacetime import transition as tr

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PENDULUM = {"kind": "spacetime", "model": "pendulum", "transcription": "bspline",
            "phases": [{"name": "swing", "steps": 40, "duration": 2.0}],
            "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                            {"type": "pose", "name": "middle", "at": 1.0, "q": {"hinge": 1.0}},
                            {"type": "pose", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0.0}}]}


def submitted(client: httpx.Client, spec: dict, timeout: float = 300) -> tuple[dict, dict]:
    """The finished job (with the spec as the server keeps it) and its Motion."""
    response = client.post("/api/jobs", json=spec)
    assert response.status_code == 202, response.text
    job = wait_for_job(client, response.json()["id"], timeout=timeout)
    assert job["status"] == "succeeded", job
    return job, client.get(f"/api/jobs/{job['id']}/result").json()


def solved(client: httpx.Client, spec: dict, timeout: float = 300) -> tuple[str, dict]:
    job, motion = submitted(client, spec, timeout)
    return job["id"], motion


def fields(response: httpx.Response) -> list[str]:
    assert response.status_code == 422, response.text
    return [d["field"] for d in response.json()["detail"]]


def test_a_window_re_solve_leaves_the_rest_of_the_motion(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        first_id, first = solved(client, PENDULUM)
        points = first["control_points"]
        assert len(points["times"]) == 43 and len(points["coordinates"]["hinge"]) == 43
        edited = json.loads(json.dumps(PENDULUM))
        edited["constraints"][1]["q"]["hinge"] = 1.5
        _, again = solved(client, {**edited, "warm_start": first_id, "window": {"t0": 0.5, "t1": 1.5}})
        assert again["solver_state"]["warm_started"]
        t, before, after = (np.asarray(z) for z in (first["times"], first["coordinates"]["hinge"],
                                                      again["coordinates"]["hinge"]))
        outside = (t < 0.5) | (t > 1.5)
        np.testing.assert_allclose(after[outside], before[outside], atol=1e-9)
        assert abs(after[np.argmin(np.abs(t - 1.0))] - 1.5) < 1e-8  # the edit inside is met

        assert "window" in fields(client.post("/api/jobs", json={**edited, "warm_start": first_id,
                                                                 "window": {"t0": 0.5, "t1": 9.0}}))
        other_id, _ = solved(client, {**PENDULUM, "transcription": "hermite_simpson"})
        assert "warm_start" in fields(client.post("/api/jobs", json={**edited, "warm_start": other_id,
                                                                     "window": {"t0": 0.5, "t1": 1.5}}))
        assert "window" in fields(client.post("/api/jobs", json={**edited, "window": {"t0": 0.5, "t1": 1.5}}))


def test_a_transition_between_two_jobs_motions(shared_server) -> None:
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        near, _ = solved(client, {"kind": "jump", "model": "luxo", "target": {"x": 0.3}})
        far, _ = solved(client, {"kind": "jump", "model": "luxo", "target": {"x": 0.5}})
        spec = {"kind": "transition", "model": "luxo", "duration": 0.6, "steps": 30,
                "first": {"job": near, "leave": 0.85}, "second": {"job": far, "enter": 0.2}}
        job, motion = submitted(client, spec)
        assert job["spec"]["first"]["times"] and job["spec"]["second"]["coordinates"]  # the clips were copied in
        assert [s["time"] for s in motion["seams"]] == [0.85, 0.85 + 0.6]
        assert {g["name"] for g in motion["ghosts"]} == {"crossfade", "hermite"}
        v = motion["validity"]
        assert v["transition_torque_rms_Nm"] <= 0.7 * v["crossfade_torque_rms_Nm"]
        assert v["transition_torque_rms_Nm"] < v["hermite_torque_rms_Nm"]

        assert "first.leave" in fields(client.post("/api/jobs", json={**spec, "first": {"job": near, "leave": 5.0}}))
        pendulum, _ = solved(client, {**PENDULUM, "transcription": "hermite_simpson"})
        assert "first.coordinates" in fields(client.post("/api/jobs", json={**spec, "first": {"job": pendulum,
                                                                                             "leave": 0.5}}))
        assert "second.job" in fields(client.post("/api/jobs", json={**spec, "second": {"job": "nope", "enter": 0.2}}))


@pytest.fixture(scope="module")
def examples_solved(shared_server) -> dict[str, tuple[dict, dict]]:
    """The control-point examples through the API as they are, each once: name -> (spec, Motion)."""
    out = {}
    with httpx.Client(base_url=shared_server.url, timeout=60) as client:
        for name in ("spacetime_bspline_luxo.json", "transition_hops.json", "transition_walk_squat.json"):
            spec = json.loads((EXAMPLES / name).read_text())
            out[name] = spec, solved(client, spec)[1]
    return out


def test_the_examples_run_as_they_are(examples_solved: dict) -> None:
    for name, (_, motion) in examples_solved.items():
        if name.startswith("transition"):
            v = motion["validity"]
            assert v["transition_unexplained_base_force_rms_N"] < 1e-3, name  # physical, and cheaper than
            assert v["transition_torque_rms_Nm"] < v["hermite_torque_rms_Nm"], name  # the smooth baseline
            assert v["transition_joint_limit_excess"] < 1e-6, name
        else:
            assert motion["control_points"] and motion["solver_state"]["transcription"] == "bspline"
            assert motion["validity"]["resimulated_flight_landing_error_m"] < 0.01


TRANSITIONS = ["transition_hops.json", "transition_walk_squat.json"]


def coordinates(motion: dict, names: list[str]) -> np.ndarray:
    return np.stack([motion["coordinates"][n] for n in names], axis=1)


@pytest.mark.parametrize("name", TRANSITIONS)
def test_the_seams_are_continuous(examples_solved: dict, name: str) -> None:
    """The transition starts at clip A's pose where it leaves A and ends at B's (moved along the floor,
    its root's x and y only) where it enters B; its velocity does not jump at either seam."""
    raw, motion = examples_solved[name]
    spec = tasks.parse_spec(raw)
    model = spec.the_model()
    names = model.coordinate_names()
    a, b = spec.first.clip(names), spec.second.clip(names)
    seams = tr.seams(model, a, spec.first.leave, b, spec.second.enter)
    qa, qb = a.state(spec.first.leave)[0], b.state(spec.second.enter)[0]
    times, q = np.asarray(motion["times"]), coordinates(motion, names)
    seam_a, seam_b = (int(np.argmin(np.abs(times - s["time"]))) for s in motion["seams"])
    shift = tr.clip_shift(model, seams, q[seam_b])
    assert np.abs(shift[[2, *range(3, len(names))]]).max() == 0.0  # only the root's x and y move clip B
    np.testing.assert_allclose(q[seam_a], qa, atol=1e-6)
    np.testing.assert_allclose(q[seam_b], qb + shift, atol=1e-6)
    assert motion["validity"]["transition_seam_velocity_jump"] < 1e-4
    assert np.all(np.diff(times) > 0)


@pytest.mark.parametrize("name", TRANSITIONS)
def test_the_transition_is_physical_and_needs_less_torque_than_the_baselines(examples_solved: dict,
                                                                              name: str) -> None:
    """The transition's contact forces explain its root, it stays within the joint limits and has no
    impulse at its seams, and it needs less torque than the Hermite interpolation (30 % less than the
    cross-fade for the hops). The walk's baselines stand on feet that are in the air (a baseline's foot
    pushes only where it touches the floor): their torques are low because a phantom force holds them
    up, which is why the cross-fade is not beaten there in torque alone."""
    raw, motion = examples_solved[name]
    v = motion["validity"]
    assert motion["solver"]["status"] == "succeeded"
    assert v["transition_unexplained_base_force_rms_N"] < 1e-3  # its contact forces explain its root motion
    assert v["transition_unexplained_base_moment_rms_Nm"] < 1e-3
    assert v["transition_joint_limit_excess"] < 1e-6  # no foot whirling past its ankle's range
    assert v["transition_torque_rms_Nm"] < v["hermite_torque_rms_Nm"]
    assert v["transition_seam_velocity_jump"] < 1e-4 and v["hermite_seam_velocity_jump"] < 1e-9
    assert v["crossfade_seam_velocity_jump"] > 0.01  # the cross-fade jumps in velocity at its seams (an impulse)
    if raw["model"] == "luxo":
        assert v["transition_torque_rms_Nm"] <= 0.7 * v["crossfade_torque_rms_Nm"]
        assert v["crossfade_unexplained_base_moment_rms_Nm"] > 0.1  # the cross-fade's contacts cannot explain it
    else:
        assert v["crossfade_unexplained_base_force_rms_N"] > 100.0  # held up by a phantom: its stance foot
        assert v["hermite_unexplained_base_force_rms_N"] > 10.0  # lifts 6 cm, the Hermite's 1.5 cm
    assert {g["name"] for g in motion["ghosts"]} == {"crossfade", "hermite"}
    for ghost in motion["ghosts"]:
        assert all(len(series) == len(motion["times"]) for series in ghost["coordinates"].values())
        assert set(ghost["bodies"]) == set(motion["bodies"])


@pytest.mark.parametrize("name", TRANSITIONS)
def test_a_standing_foot_is_held_on_all_its_points_with_the_grounds_give(examples_solved: dict, name: str) -> None:
    """The walk stands on a foot the soft ground left tilted (heel and toe mm apart in height): both
    points hold it, each within the give of where it was held and still horizontally, so that the foot
    rolls flat with both pushing (held on its heel alone it was a pivot the figure balanced on by
    whirling its other foot)."""
    raw, motion = examples_solved[name]
    spec = tasks.parse_spec(raw)
    model = spec.the_model()
    names = model.coordinate_names()
    seams = tr.seams(model, spec.first.clip(names), spec.first.leave, spec.second.clip(names), spec.second.enter)
    if raw["model"] == "luxo":
        assert seams.give == 0.0  # a spacetime clip stands level
        return
    assert sorted(seams.leaving) == ["heel_r", "toe_r"] and len(seams.entering) == 4
    assert 1e-3 < seams.give < 5e-3
    figure = tr.Figure.of(model)
    times = np.asarray(motion["times"])
    inside = (times >= motion["seams"][0]["time"] + 0.05) & (times <= motion["seams"][1]["time"])  # settled
    q = coordinates(motion, names)[inside]
    position = np.stack([np.asarray(figure.contact_function()(x, np.zeros(figure.nv))[0]) for x in q])
    for point in seams.leaving:  # held at the nodes; between them the spline may drift a tenth of a millimetre
        k = figure.contacts.index(point)
        assert np.ptp(position[:, 0, k]) < 5e-4
        assert np.ptp(position[:, 1, k]) <= 2 * seams.give + 5e-4

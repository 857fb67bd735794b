"""Closed-loop replay (`controller: lqr`) of motions made elsewhere, on figures the other controllers refuse:
the acrobot's spacetime swing-up held upright, the biped's inverse-dynamics squat on its own feet (heavier
and pushed), the Luxo jump landing where it was planned; each beside the open-loop replay of its torques."""

import json
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.dynamics.figure import Figure
from physanim.models.library import load_model
from physanim.tasks import tracking

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def example(name: str) -> dict:
    return json.loads((EXAMPLES / name).read_text())


def replay(data: dict):  # noqa: ANN201
    return tracking.solve(tracking.TrackingSpec.model_validate(data)).motion


def test_the_acrobot_swing_up_from_spacetime_ends_upright_and_stays() -> None:
    swing = tasks.solve(tasks.parse_spec(example("spacetime_acrobot.json"))).motion
    end = swing.times[-1]
    motion = replay({"kind": "tracking", "duration": end + 2.0, "objects": [
        {"type": "figure", "name": "acrobot", "model": "acrobot", "controller": "lqr",
         "reference": {"times": swing.times, "coordinates": swing.coordinates,
                       "torques": {"elbow_motor": swing.forces["elbow_motor"]}}}]})
    t = np.asarray(motion.times)
    shoulder, elbow = np.asarray(motion.coordinates["shoulder"]), np.asarray(motion.coordinates["elbow"])
    held = t >= end - 1e-9  # the 2 s after the reference ends
    assert held.sum() > 1 and t[-1] - end == pytest.approx(2.0, abs=1e-3)  # (whole steps of 1 ms)
    assert np.max(np.abs(shoulder[held] - np.pi)) < 0.05 and np.max(np.abs(elbow[held])) < 0.05
    # its own torques alone do not get it there: the open-loop replay is reported, far off
    assert motion.validity["acrobot.open_loop.final_body_error_m"] > 0.5
    assert motion.validity["acrobot.final_body_error_m"] < 0.01
    assert [g.name for g in motion.ghosts] == ["reference", "open_loop"]


def test_the_biped_squat_is_replayed_on_its_own_feet_heavier_and_pushed() -> None:
    spec = example("tracking_biped_squat_replay.json")
    figure = spec["objects"][0]
    assert figure["mismatch"]["masses"] == {"torso": 1.1} and figure["mismatch"]["pushes"][0]["force"][0] == 100
    motion = replay(spec)
    v = motion.validity
    assert v["biped.max_joint_rms_error_rad"] < 0.05  # every joint within 0.05 rad RMS
    # both feet down throughout: each carries weight at every sample (after the first, where the reference
    # sets them exactly on the floor, not yet pressing it), and no point of a foot rises 5 mm (a foot rocks
    # on the soft floor, toe up by at most 4 mm)
    for side in ("l", "r"):
        load = np.asarray(motion.forces[f"contact:heel_{side}:normal"]) + motion.forces[f"contact:toe_{side}:normal"]
        assert np.all(load[1:] > 0)
    biped = Figure.of(load_model("biped"))
    q = np.stack([motion.coordinates[c] for c in biped.coordinates], 1)
    points = np.array(biped.contact_function().map(len(q))(q.T, np.zeros((biped.nv, len(q))))[0])
    assert points[1].max() < 0.005
    assert v["biped.lowest_body_origin_m"] > 0.05  # the feet's origins are above the floor, nothing below it
    assert v["biped.open_loop.final_body_error_m"] > 0.5  # its torques open loop: it falls
    # the push did push: without it the torso's path differs by centimetres (8 cm at the most)
    calm = replay({**spec, "objects": [{**figure, "mismatch": {"masses": {"torso": 1.1}}}]})
    moved = np.abs(np.asarray(motion.coordinates["base_x"]) - calm.coordinates["base_x"])
    assert moved.max() > 0.01


@pytest.fixture(scope="module")
def luxo() -> dict:
    """The example's spec; its design is made by the first replay and kept in the process for the others."""
    return example("tracking_luxo_replay.json")


def heavier(spec: dict, scale: float) -> dict:
    return {**spec, "objects": [{**spec["objects"][0], "mismatch": {"masses": {"base": scale}}}]}


def landed_standing(motion, error: float) -> None:  # noqa: ANN001
    v = motion.validity
    assert v["lamp.final_base_error_m"] < error and v["lamp.final_body_error_m"] < error  # landed, standing
    # ... by the way it was planned, not by some other path to the same end: no somersault, nothing under the
    # floor (only heel and toe meet it), every body within 10 cm of the reference's on average
    assert v["lamp.rms_body_error_m"] < 0.1 and v["lamp.lowest_body_origin_m"] > -0.01
    assert max(abs(x) for x in motion.coordinates["base_theta"]) < 1.0


def test_the_luxo_jump_replayed_in_closed_loop_lands_where_it_was_planned(luxo: dict) -> None:
    reference = luxo["objects"][0]["reference"]
    assert reference["coordinates"]["base_x"][-1] == pytest.approx(0.4, abs=1e-6)  # the jump to 0.4 m
    motion = replay(luxo)
    landed_standing(motion, 0.02)
    assert motion.validity["lamp.open_loop.final_body_error_m"] > 0.5  # its torques alone: it falls over
    # the ghosts are the reference and the open-loop replay over the same samples
    ref, opened = motion.ghosts
    assert len(ref.coordinates["base_x"]) == len(motion.times) == len(opened.coordinates["base_x"])
    assert ref.coordinates["base_x"][-1] == pytest.approx(0.4, abs=1e-6)


@pytest.mark.parametrize("scale", [1.1, 1.05])
def test_the_luxo_jump_lands_with_its_base_heavier_than_designed(luxo: dict, scale: float) -> None:
    """Designed on the lamp as declared, replayed with the base 10 % (and 5 %) heavier: within 5 cm, standing."""
    motion = replay(heavier(luxo, scale))
    landed_standing(motion, 0.05)
    assert "lamp.open_loop.final_base_error_m" in motion.validity  # the open-loop replay beside it


def lamp(**figure: object) -> dict:
    spec = example("tracking_luxo_replay.json")
    return {**spec, "objects": [{**spec["objects"][0], **figure}]}


@pytest.mark.parametrize(("change", "words"), [
    ({"reference": None}, "controller 'lqr' replays a motion"),
    ({"reference": {"times": [0, 1], "coordinates": {"hip": [0, 0]}}}, "has no coordinate(s) ['hip']"),
    ({"reference": {"times": [0, 1], "coordinates": {"ankle": [0, 0]}, "torques": {"wing": [0, 0]}}},
     "reference.torques: model 'luxo' has no actuator(s) ['wing']"),
    ({"mismatch": {"masses": {"tail": 1.1}}}, "mismatch: model 'luxo' has no body 'tail'"),
    ({"model": "humanoid", "reference": {"times": [0, 1], "coordinates": {"knee_l": [0, 0]}}},
     "has ball or free joints"),
])
def test_what_lqr_cannot_replay_is_refused_in_words(change: dict, words: str) -> None:
    with pytest.raises(ValidationError) as error:
        tracking.TrackingSpec.model_validate(lamp(**change))
    assert words in str(error.value)


def test_a_replayed_figure_stands_alone_and_a_mismatch_needs_lqr() -> None:
    spec = lamp()
    arm = {"type": "figure", "name": "arm", "model": "double_pendulum", "controller": "none"}
    with pytest.raises(ValidationError, match="replayed alone"):
        tracking.TrackingSpec.model_validate({**spec, "objects": [*spec["objects"], arm]})
    with pytest.raises(ValidationError, match="mismatch is for controller 'lqr'"):
        tracking.TrackingSpec.model_validate({"kind": "tracking", "objects": [
            {**arm, "controller": "computed_torque", "joints": {"shoulder": {"keyframes": [{"time": 0, "value": [0]}]}},
             "mismatch": {"masses": {"upper": 1.1}}}]})


def test_a_design_cut_short_by_a_stop_is_not_kept_for_the_next_run() -> None:
    """The design is kept per process for a re-run; one stopped mid-way (a cancelled job) is not."""
    t = np.linspace(0.0, 1.0, 21)
    spec = tracking.TrackingSpec.model_validate({"kind": "tracking", "duration": 1.0, "objects": [
        {"type": "figure", "name": "acrobot", "model": "acrobot", "controller": "lqr",
         "reference": {"times": t.tolist(), "coordinates": {"shoulder": (0.4 * np.sin(np.pi * t)).tolist()}}}]})
    stopped = tracking.solve(spec, should_stop=lambda: True).motion
    assert stopped.solver.status == "cancelled" and stopped.validity["acrobot.design_iterations"] == 0
    full = tracking.solve(spec).motion
    assert full.solver.status == "succeeded" and full.validity["acrobot.design_iterations"] >= 1
    again = tracking.solve(spec).motion  # kept: the same design
    assert again.coordinates == full.coordinates

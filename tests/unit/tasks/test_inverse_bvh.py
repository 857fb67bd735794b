"""A BVH clip as the `inverse` task's trajectory and as a tracking figure's reference (motion/capture.py,
motion/bvh_read.py): the clip a motion was exported to gives the same forces (the same tracked motion) as
that motion's own samples, renamed joints go through a mapping, and a clip that does not fit the model is
refused at `trajectory.bvh` or `trajectory.mapping`, saying what is wrong."""

import json
import re
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.models import load_model
from physanim.motion.export import FORMATS

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def forces(spec: dict) -> dict[str, np.ndarray]:
    return {k: np.array(v) for k, v in tasks.solve(tasks.parse_spec(spec)).motion.forces.items()}


def assert_same_forces(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    scale = max(np.abs(v).max() for v in a.values())
    for name in a:
        np.testing.assert_allclose(b[name], a[name], atol=1e-8 * scale, err_msg=name)


@pytest.fixture(scope="module")
def squat() -> tuple[dict, str]:
    spec = json.loads((EXAMPLES / "inverse_biped_squat.json").read_text())
    parsed = tasks.parse_spec(spec)
    text = FORMATS["bvh"].write(tasks.solve(parsed).motion, tasks.model_of(parsed)).decode()
    return spec, text


def test_a_bvh_clip_gives_the_forces_of_the_same_motion_given_as_samples(squat) -> None:
    spec, text = squat
    assert_same_forces(forces(spec), forces({**spec, "trajectory": {"bvh": text}}))


def test_a_3d_clip_with_ball_joints_and_a_free_root_gives_the_same_forces() -> None:
    model = load_model("humanoid")
    rng = np.random.default_rng(11)
    v0 = dict(zip(model.velocity_names(), rng.normal(scale=2.0, size=model.nv).tolist(), strict=True))
    thrown = {"kind": "simulate", "model": "humanoid", "duration": 0.3, "contact": False, "q0": {"root_y": 2.0},
              "v0": v0, "output_every": 10}
    motion = tasks.solve(tasks.parse_spec(thrown)).motion
    samples = {"times": motion.times, "values": motion.coordinates}
    inverse = {"kind": "inverse", "model": "humanoid", "contact": False}
    text = FORMATS["bvh"].write(motion, model).decode()
    assert_same_forces(forces({**inverse, "trajectory": samples}), forces({**inverse, "trajectory": {"bvh": text}}))


def test_joints_called_otherwise_are_mapped_and_lengths_scaled(squat) -> None:
    spec, text = squat
    renamed = re.sub(r"\b(JOINT|ROOT) (\w+)", lambda m: f"{m[1]} Mocap_{m[2]}", text)
    # a clip in centimetres: its root's positions (the first two channels of each frame) times 100
    head, frames = renamed.split("Frame Time:")
    lines = frames.splitlines()
    scaled = [" ".join(f"{float(v) * (100 if k < 3 else 1):.12g}" for k, v in enumerate(line.split()))
              for line in lines[1:]]
    clip = head + "Frame Time:" + lines[0] + "\n" + "\n".join(scaled) + "\n"
    mapping = {f"Mocap_{j}": j for j in ("base", "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r")}
    assert_same_forces(forces(spec), forces({**spec, "trajectory": {"bvh": clip, "mapping": mapping,
                                                                    "scale": 0.01}}))


def refusal(spec: dict, trajectory: dict) -> tuple[tuple, str]:
    with pytest.raises(ValidationError) as caught:
        tasks.parse_spec({**spec, "trajectory": trajectory})
    error = caught.value.errors()[0]
    return error["loc"][1:], error["msg"]


def test_a_clip_that_does_not_fit_is_refused_at_its_field_in_words(squat) -> None:
    spec, text = squat
    loc, msg = refusal(spec, {"bvh": text.replace("CHANNELS 1 Zrotation", "CHANNELS 2 Zrotation", 1)})
    assert loc == ("trajectory", "bvh") and "says CHANNELS 2 but lists 1" in msg
    short = text.splitlines()
    short[-1] = " ".join(short[-1].split()[:-1])
    loc, msg = refusal(spec, {"bvh": "\n".join(short)})
    assert loc == ("trajectory", "bvh") and "has 11 values; the hierarchy's channels are 12" in msg
    loc, msg = refusal(spec, {"bvh": text, "mapping": {"LeftKnee": "knee_l"}})
    assert loc == ("trajectory", "mapping") and "'LeftKnee' is not in the BVH" in msg
    loc, msg = refusal(spec, {"bvh": text, "mapping": {"knee_l": "elbow"}})
    assert loc == ("trajectory", "mapping") and "'elbow' is not a moving joint of model biped" in msg
    loc, msg = refusal(spec, {"bvh": text.replace("JOINT knee_l", "JOINT LeftKnee")})
    assert loc == ("trajectory", "bvh") and "no joint for knee_l" in msg
    loc, msg = refusal(spec, {"bvh": text, "mapping": {"knee_l": "ankle_l", "ankle_l": "knee_l"}})
    assert loc == ("trajectory", "mapping") and "hangs from" in msg
    no_turn = text.replace("JOINT knee_l\n    {\n      OFFSET 0 -0.45 0\n      CHANNELS 1 Zrotation",
                           "JOINT knee_l\n    {\n      OFFSET 0 -0.45 0\n      CHANNELS 1 Xposition")
    assert no_turn != text
    loc, msg = refusal(spec, {"bvh": no_turn})
    assert loc == ("trajectory", "bvh") and "'knee_l' has no rotation channels" in msg
    loc, msg = refusal({**spec, "model": "humanoid"}, {"bvh": text})
    assert loc == ("trajectory", "bvh") and "no joint for" in msg


def test_a_tracking_figure_follows_a_bvh_clip_as_it_follows_the_samples() -> None:
    swing = {"kind": "simulate", "model": "double_pendulum", "duration": 0.5, "q0": [1.0, -0.5], "output_every": 10}
    motion = tasks.solve(tasks.parse_spec(swing)).motion
    text = FORMATS["bvh"].write(motion, load_model("double_pendulum")).decode()

    def tracked(reference: dict) -> dict[str, list[float]]:
        spec = {"kind": "tracking", "duration": 0.5, "objects": [
            {"type": "figure", "name": "arm", "model": "double_pendulum", "reference": reference}]}
        return tasks.solve(tasks.parse_spec(spec)).motion.coordinates

    by_samples = tracked({"times": motion.times, "coordinates": motion.coordinates, "interpolation": "linear"})
    by_clip = tracked({"bvh": text, "interpolation": "linear"})
    assert by_samples.keys() == by_clip.keys()
    for name in by_samples:
        np.testing.assert_allclose(by_clip[name], by_samples[name], atol=1e-9, err_msg=name)
    with pytest.raises(ValidationError, match="no joint for elbow"):
        tracked({"bvh": text.replace("JOINT elbow", "JOINT Elbow")})

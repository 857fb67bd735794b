"""Motions out as CSV and BVH (physanim/motion/export): CSV's header units and numbers read back exactly with
Python's csv module; BVH read by an independent reader (PyPI `bvh`) and posed by forward kinematics written
here (world = parent * T(OFFSET) * T(position channels) * R(rotation channels, in file order), scipy's
intrinsic Euler angles) lands every segment where physanim's own kinematics put its body, and gives back the
joint angles and root position."""

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from bvh import Bvh
from scipy.spatial.transform import Rotation

from physanim import tasks
from physanim.models import load_model
from physanim.motion import Motion
from physanim.motion.export import FORMATS, NotExportable
from physanim.motion.export.bvh import skeleton

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def solved(spec: dict) -> tuple[Motion, object]:
    parsed = tasks.parse_spec(spec)
    return tasks.solve(parsed).motion, tasks.model_of(parsed)


@pytest.fixture(scope="module")
def squat() -> tuple[Motion, object]:
    return solved(json.loads((EXAMPLES / "inverse_biped_squat.json").read_text()))


@pytest.fixture(scope="module")
def tumbling_humanoid() -> tuple[Motion, object]:
    """A humanoid thrown spinning in the air: every ball joint and the free root turn far from identity."""
    model = load_model("humanoid")
    rng = np.random.default_rng(7)
    v0 = dict(zip(model.velocity_names(), rng.normal(scale=3.0, size=model.nv).tolist(), strict=True))
    return solved({"kind": "simulate", "model": "humanoid", "duration": 0.4, "contact": False,
                   "q0": {"root_y": 2.0, "waist_qw": 0.6, "waist_qx": 0.8}, "v0": v0, "output_every": 4})


def read_csv(data: bytes) -> tuple[list[str], np.ndarray]:
    rows = list(csv.reader(io.StringIO(data.decode())))
    return rows[0], np.array(rows[1:], dtype=float)


def test_csv_names_units_by_joint_type_and_reads_back_exactly(squat) -> None:
    motion, model = squat
    header, values = read_csv(FORMATS["csv"].write(motion, model))
    assert header[:5] == ["t [s]", "base_x [m]", "base_y [m]", "base_theta [rad]", "hip_l [rad]"]
    # inverse dynamics names generalized forces by their DOF: the unit tells them from the coordinates
    assert {"base_x [N]", "base_theta [N m]", "hip_l [N m]", "contact:toe_r:normal [N]"} <= set(header)
    assert len(set(header)) == len(header)
    assert values[:, 0].tolist() == motion.times
    assert values[:, header.index("hip_l [rad]")].tolist() == motion.coordinates["hip_l"]
    assert values[:, header.index("hip_l [N m]")].tolist() == motion.forces["hip_l"]
    assert values[:, header.index("contact:toe_r:normal [N]")].tolist() == motion.forces["contact:toe_r:normal"]


def test_csv_units_of_prismatic_joints_actuators_and_quaternions() -> None:
    hopper, model = solved({"kind": "simulate", "model": "hopper", "duration": 0.05, "q0": {"base_y": 1.0}})
    header, _ = read_csv(FORMATS["csv"].write(hopper, model))
    assert {"leg [m]", "hip [rad]", "leg_thrust [N]", "hip_motor [N m]"} <= set(header)
    humanoid = load_model("humanoid")
    from physanim.motion.export.csv import coordinate_units, force_units
    assert coordinate_units(humanoid)["root_qw"] == "-" and coordinate_units(humanoid)["root_z"] == "m"
    assert force_units(humanoid)["root_vx"] == "N" and force_units(humanoid)["hip_l_z"] == "N m"
    # without a model nothing is guessed
    header, _ = read_csv(FORMATS["csv"].write(hopper, None))
    assert header[:3] == ["t [s]", "base_x [?]", "base_y [?]"] and "contact:foot:normal [N]" in header


def bvh_world_poses(reader: Bvh) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{BVH joint: (positions (N, 3), rotations (N, 3, 3))} by forward kinematics over the reader's numbers."""
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    n = reader.nframes
    for name in reader.get_joints_names():
        channels = reader.joint_channels(name)
        values = np.array(reader.frames_joint_channels(name, channels), dtype=float).reshape(n, len(channels))
        offset = np.array(reader.joint_offset(name), dtype=float)
        local_p = offset + sum((values[:, k, None] * np.eye(3)[i] for k, c in enumerate(channels)
                                for i, a in enumerate("XYZ") if c == f"{a}position"), np.zeros((n, 3)))
        turns = "".join(c[0] for c in channels if c.endswith("rotation"))
        angles = values[:, [k for k, c in enumerate(channels) if c.endswith("rotation")]]
        identity = np.tile(np.eye(3), (n, 1, 1))
        local_R = Rotation.from_euler(turns, angles, degrees=True).as_matrix() if turns else identity
        parent = reader.joint_parent(name)
        if parent is None:
            out[name] = (local_p, local_R)
        else:
            p_up, R_up = out[parent.name]
            out[name] = (p_up + np.einsum("nij,nj->ni", R_up, local_p), R_up @ local_R)
    return out


def assert_bvh_poses_the_bodies(motion: Motion, model, reader: Bvh) -> None:
    bodies = {b.joint_name: b.name for b in model.bodies}
    for name, (p, R) in bvh_world_poses(reader).items():
        track = motion.bodies[bodies[name]]
        np.testing.assert_allclose(p, track.position, atol=1e-6, err_msg=name)  # m
        expected = Rotation.from_quat(np.array(track.quaternion)[:, [1, 2, 3, 0]]).as_matrix()
        turn = Rotation.from_matrix(np.swapaxes(R, 1, 2) @ expected).magnitude()
        assert turn.max() < 1e-6, name  # rad


def test_bvh_of_a_planar_biped_gives_back_its_joint_angles_and_root(squat) -> None:
    motion, model = squat
    reader = Bvh(FORMATS["bvh"].write(motion, model).decode())
    assert reader.get_joints_names() == ["base", "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"]
    assert reader.nframes == len(motion.times) and reader.frame_time == pytest.approx(0.02, abs=1e-12)
    assert reader.joint_channels("knee_l") == ["Zrotation"]
    assert reader.joint_offset("knee_l") == model.body("shin_l").joint.position  # the placement in the thigh
    for joint in ("hip_l", "knee_l", "ankle_r"):
        angle = np.radians(np.array(reader.frames_joint_channels(joint, ["Zrotation"]), dtype=float)[:, 0])
        np.testing.assert_allclose(angle, motion.coordinates[joint], atol=1e-6)
    root = np.array(reader.frames_joint_channels("base", ["Xposition", "Yposition", "Zrotation"]), dtype=float)
    np.testing.assert_allclose(root[:, :2], np.c_[motion.coordinates["base_x"], motion.coordinates["base_y"]],
                               atol=1e-6)
    np.testing.assert_allclose(np.radians(root[:, 2]), motion.coordinates["base_theta"], atol=1e-6)
    assert_bvh_poses_the_bodies(motion, model, reader)


def test_bvh_of_a_3d_humanoid_gives_back_ball_joints_and_the_free_root(tumbling_humanoid) -> None:
    motion, model = tumbling_humanoid
    reader = Bvh(FORMATS["bvh"].write(motion, model).decode())
    assert "neck" not in reader.get_joints_names()  # the welded head is merged into the torso
    assert reader.joint_channels("root") == ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation",
                                             "Yrotation"]
    np.testing.assert_allclose(np.array(reader.frames_joint_channels("root", ["Xposition", "Yposition",
                                                                             "Zposition"]), dtype=float),
                               np.c_[[motion.coordinates[f"root_{a}"] for a in "xyz"]].T, atol=1e-6)
    for joint in ("waist", "hip_l", "shoulder_r"):  # the ball's rotation, from its own quaternion
        quat = np.c_[[motion.coordinates[f"{joint}_q{a}"] for a in "xyzw"]].T
        angles = np.array(reader.frames_joint_channels(joint, ["Zrotation", "Xrotation", "Yrotation"]), dtype=float)
        turn = Rotation.from_euler("ZXY", angles, degrees=True).inv() * Rotation.from_quat(quat)
        assert turn.magnitude().max() < 1e-6 and np.ptp(np.array(quat)[:, 0]) > 0.1, joint
    knee = np.radians(np.array(reader.frames_joint_channels("knee_l", ["Zrotation"]), dtype=float)[:, 0])
    np.testing.assert_allclose(knee, motion.coordinates["knee_l"], atol=1e-6)
    assert_bvh_poses_the_bodies(motion, model, reader)


def test_bvh_merges_welded_bodies_and_slides_prismatic_joints() -> None:
    pendulum, model = solved({"kind": "simulate", "model": "double_pendulum", "duration": 0.2, "q0": [1.0, -0.5]})
    segments = skeleton(model)
    assert [s.name for s in segments] == ["shoulder", "elbow"]
    assert segments[1].end.tolist() == [0.0, -1.0, 0.0]  # the welded bob is the elbow's End Site
    reader = Bvh(FORMATS["bvh"].write(pendulum, model).decode())
    assert_bvh_poses_the_bodies(pendulum, model, reader)
    hopper, model = solved({"kind": "simulate", "model": "hopper", "duration": 0.3, "q0": {"base_y": 1.0}})
    reader = Bvh(FORMATS["bvh"].write(hopper, model).decode())
    assert reader.joint_channels("leg") == ["Xposition", "Yposition", "Zposition"]
    assert_bvh_poses_the_bodies(hopper, model, reader)


def test_bvh_resamples_uneven_samples_onto_an_even_grid(squat) -> None:
    motion, model = squat
    keep = [*range(0, 50), *range(50, 101, 2)]  # 0.02 s, then 0.04 s
    uneven = motion.model_copy(update={"times": [motion.times[k] for k in keep], "coordinates": {
        name: [v[k] for k in keep] for name, v in motion.coordinates.items()}})
    reader = Bvh(FORMATS["bvh"].write(uneven, model).decode())
    assert reader.frame_time == pytest.approx(0.02, abs=1e-12) and reader.nframes == 101
    knee = np.radians(np.array(reader.frames_joint_channels("knee_l", ["Zrotation"]), dtype=float)[:, 0])
    grid = np.linspace(0.0, 2.0, 101)
    np.testing.assert_allclose(knee, np.interp(grid, uneven.times, uneven.coordinates["knee_l"]), atol=1e-9)


def test_a_motion_without_a_skeleton_is_not_exportable_as_bvh(squat) -> None:
    motion, _ = squat
    with pytest.raises(NotExportable, match="no skeleton"):
        FORMATS["bvh"].write(motion.model_copy(update={"kind": "particle"}), None)
    with pytest.raises(NotExportable, match="lacks the coordinates"):
        FORMATS["bvh"].write(motion, load_model("hopper"))


@pytest.mark.parametrize(("example", "model"), [
    ("inverse_biped_squat", "biped"), ("jump_default", "luxo"), ("transition_hops", "luxo"),  # model, the_model()
    ("san_run", "quadruped"), ("tune_swimmer", "swimmer"),  # a creature's model
    ("particle", None), ("fish_learn_swim", None), ("tracking_reference", None)])
def test_the_model_a_job_is_exported_with_comes_from_its_spec(example: str, model: str | None) -> None:
    found = tasks.model_of(tasks.parse_spec(json.loads((EXAMPLES / f"{example}.json").read_text())))
    assert (found and found.name) == model

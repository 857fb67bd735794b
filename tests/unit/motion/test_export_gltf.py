"""glTF export: the shapes' triangles face the way their normals point; the exported scenes of a planar
squat, the Luxo jump, a 3D humanoid, a particle and a bending fish (its surface a skinned mesh) pass the
Khronos glTF validator with no error or warning, as .gltf and as .glb; and three.js's GLTFLoader and
AnimationMixer play a .glb to the Motion's poses, the fish's skin onto its nodes (frontend/tests/gltf_pose.mjs,
in node)."""

from __future__ import annotations

import base64
import json
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

from physanim import tasks
from physanim.models.geometry import Geometry
from physanim.models.mass_spring import load_body
from physanim.motion import Motion
from physanim.motion.document import SolverReport
from physanim.motion.export import FORMATS, NotExportable
from physanim.motion.export.gltf import document, write_glb, write_gltf
from physanim.motion.export.meshes import geometry_mesh
from physanim.motion.mass_spring import mass_spring_motion

REPO = Path(__file__).resolve().parents[3]
FRONTEND = REPO / "frontend"
EXAMPLES = REPO / "examples"

SPECS = {
    "biped_squat": json.loads((EXAMPLES / "inverse_biped_squat.json").read_text()),
    "luxo_jump": json.loads((EXAMPLES / "jump_default.json").read_text()),
    "humanoid_fall": {"kind": "simulate", "model": "humanoid", "duration": 0.2, "dt": 1e-3, "q0": {"root_y": 1.0}},
    "particle": json.loads((EXAMPLES / "particle.json").read_text()),
}


def bending_fish() -> Motion:
    """The built-in fish's nodes carried along a travelling wave (no physics: a shape that bends over 1 s)."""
    body = load_body("fish")
    rest = np.array([n.position for n in body.nodes])
    t = np.arange(101) * 0.01
    along = (rest[:, 0] - rest[:, 0].min()) / np.ptp(rest[:, 0])
    nodes = np.repeat(rest[None], len(t), axis=0)
    nodes[:, :, 2] += 0.05 * along[None] * np.sin(2 * np.pi * (t[:, None] - along[None]))
    nodes[:, :, 0] += 0.3 * t[:, None]
    x = np.concatenate([nodes.reshape(len(t), -1), np.zeros((len(t), 3 * len(rest)))], axis=1)
    report = SolverReport(name="wave", status="succeeded", return_status="done", iterations=0, wall_time_s=0.0)
    return mass_spring_motion("fish", body, 0.01, x, np.zeros((len(t) - 1, len(body.muscles))), report, every=1)


@pytest.fixture(scope="session")
def motions() -> dict[str, Motion]:
    solved = {name: tasks.solve(tasks.parse_spec(spec)).motion for name, spec in SPECS.items()}
    return solved | {"fish": bending_fish()}


@pytest.fixture(scope="session")
def node() -> str:
    found = shutil.which("node")
    if found is None:
        pytest.skip("node is not installed: the glTF validator and three.js's loader run in node")
    if not (FRONTEND / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("frontend/node_modules/gltf-validator is missing: run `make install` (npm ci in frontend/)")
    return found


def validate(node: str, path: Path) -> dict:
    run = subprocess.run([node, "tests/validate_gltf.mjs", str(path)], cwd=FRONTEND, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-3000:]
    return json.loads(run.stdout)


SHAPES = [Geometry(type="sphere", size=[0.1]), Geometry(type="box", size=[0.2, 0.1, 0.4]),
          Geometry(type="capsule", size=[0.05, 0.3]), Geometry(type="cylinder", size=[0.08, 0.2]),
          Geometry(type="capsule", size=[0.04, 0.2], position=(0.1, -0.2, 0.3), quaternion=(0.8, 0.6, 0.0, 0.0))]


@pytest.mark.parametrize("shape", SHAPES, ids=lambda g: g.type)
def test_each_triangle_faces_the_way_its_vertex_normals_point(shape: Geometry) -> None:
    mesh = geometry_mesh(shape)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0)
    a, b, c = (mesh.positions[mesh.triangles[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    area = np.linalg.norm(face, axis=1)
    assert area.min() > 1e-9, "a degenerate triangle (a pole's quad not collapsed)"
    mean_normal = mesh.normals[mesh.triangles].mean(axis=1)
    assert (np.einsum("ij,ij->i", face, mean_normal) / area > 0.5).all()  # counter-clockwise seen from outside
    # the body's frame: each shape's centre is its offset
    assert np.allclose((mesh.positions.min(axis=0) + mesh.positions.max(axis=0)) / 2, shape.position, atol=1e-9)


def test_a_shape_lies_on_its_surface_and_its_normal_is_the_surfaces() -> None:
    radius, length = 0.05, 0.3
    mesh = geometry_mesh(Geometry(type="capsule", size=[radius, length]))
    p = mesh.positions
    # the nearest point of the axis segment: the normal points from it to the vertex, one radius away
    axis_point = np.column_stack([np.zeros(len(p)), np.clip(p[:, 1], -length / 2, length / 2), np.zeros(len(p))])
    assert np.allclose(np.linalg.norm(p - axis_point, axis=1), radius)
    assert np.allclose((p - axis_point) / radius, mesh.normals, atol=1e-12)
    assert np.ptp(p[:, 1]) == pytest.approx(length + 2 * radius)


@pytest.mark.parametrize("name", [*SPECS, "fish"])
@pytest.mark.parametrize("fmt", ["gltf", "glb"])
def test_the_khronos_validator_finds_no_error(node: str, motions: dict[str, Motion], tmp_path: Path,
                                              name: str, fmt: str) -> None:
    path = tmp_path / f"{name}.{fmt}"
    path.write_bytes(FORMATS[fmt].write(motions[name], None))
    report = validate(node, path)
    issues = report["issues"]
    warnings = [m for m in issues["messages"] if m["severity"] == 1]
    assert issues["numErrors"] == 0, json.dumps(issues["messages"][:20], indent=1)
    assert not warnings, f"validator warnings: {json.dumps(warnings[:20], indent=1)}"
    info = report["info"]
    assert info["animationCount"] == 1
    skinned = motions[name].surface is not None
    assert info["drawCallCount"] == sum(len(b.geometry) for b in motions[name].model.bodies) + skinned
    assert info["hasSkins"] == skinned


def test_the_gltf_and_the_glb_hold_the_same_scene(motions: dict[str, Motion]) -> None:
    motion = motions["luxo_jump"]
    glb = write_glb(motion)
    magic, version, length = struct.unpack_from("<III", glb)
    assert (glb[:4], version, length) == (b"glTF", 2, len(glb))
    json_length, json_type = struct.unpack_from("<II", glb, 12)
    assert json_type == 0x4E4F534A
    from_glb = json.loads(glb[20:20 + json_length])
    bin_length, bin_type = struct.unpack_from("<II", glb, 20 + json_length)
    assert bin_type == 0x004E4942
    binary = glb[28 + json_length:28 + json_length + bin_length]

    from_gltf = json.loads(write_gltf(motion))
    uri = from_gltf["buffers"][0].pop("uri")
    assert uri.startswith("data:application/octet-stream;base64,")
    assert base64.b64decode(uri.split(",", 1)[1]) == binary[:from_glb["buffers"][0]["byteLength"]]
    assert from_gltf == from_glb


def test_the_animation_keys_each_body_at_the_motions_times(motions: dict[str, Motion]) -> None:
    motion = motions["humanoid_fall"]
    gltf, _ = document(motion)
    names = [n["name"] for n in gltf["nodes"]]
    assert set(names) == set(motion.bodies)
    channels = gltf["animations"][0]["channels"]
    assert {(c["target"]["node"], c["target"]["path"]) for c in channels} == \
        {(i, p) for i in range(len(names)) for p in ("translation", "rotation")}
    times = gltf["accessors"][gltf["animations"][0]["samplers"][0]["input"]]
    assert times["count"] == len(motion.times) and times["max"] == [pytest.approx(motion.times[-1], abs=1e-6)]


def test_repeated_sample_times_keep_the_later_pose(motions: dict[str, Motion]) -> None:
    motion = motions["particle"].model_copy(deep=True)
    motion.times[1] = motion.times[0]  # a phase boundary written twice
    gltf, _ = document(motion)
    assert gltf["accessors"][gltf["animations"][0]["samplers"][0]["input"]]["count"] == len(motion.times) - 1


def test_a_motion_without_bodies_is_not_exportable(motions: dict[str, Motion]) -> None:
    motion = motions["particle"].model_copy(update={"bodies": {}})
    with pytest.raises(NotExportable, match="no bodies"):
        write_glb(motion)


@pytest.mark.parametrize("name", ["biped_squat", "luxo_jump", "humanoid_fall", "fish"])
def test_three_plays_the_glb_to_the_motions_poses(node: str, motions: dict[str, Motion], tmp_path: Path,
                                                 name: str) -> None:
    motion = motions[name]
    path = tmp_path / f"{name}.glb"
    path.write_bytes(write_glb(motion))
    samples = [len(motion.times) - 1, len(motion.times) // 2]  # the final pose, and one on the way
    run = subprocess.run([node, "tests/gltf_pose.mjs", str(path), json.dumps([motion.times[k] for k in samples])],
                         cwd=FRONTEND, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-3000:]
    played = json.loads(run.stdout)["poses"]
    for k, pose in zip(samples, played, strict=True):
        skin_nodes = {f"{motion.model.name} nodes", f"{motion.model.name} skin"} if motion.surface else set()
        assert set(pose["bodies"]) == set(motion.bodies) | skin_nodes
        if motion.surface:  # the skin's vertex i is the body's node i, where the Motion has it
            skinned = np.array(pose["skins"][f"{motion.model.name} skin"])
            nodes = np.array([motion.bodies[n].position[k] for n in motion.surface.nodes])
            assert np.abs(skinned - nodes).max() < 1e-6
        for body, track in motion.bodies.items():
            position = np.array(track.position[k])
            quaternion = np.array(track.quaternion[k]) / np.linalg.norm(track.quaternion[k])
            got_p, got_q = np.array(pose["bodies"][body]["position"]), np.array(pose["bodies"][body]["quaternion"])
            assert np.abs(got_p - position).max() < 1e-6, (body, motion.times[k], got_p, position)
            assert min(np.abs(got_q - quaternion).max(), np.abs(got_q + quaternion).max()) < 1e-6, (body, k)

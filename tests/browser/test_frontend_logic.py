"""The page's pure modules, run by node: its own test files (node's test runner, no framework to
install), and two cross-checks against the server's code: the page's forward kinematics (pose
previews) against physanim.dynamics.body_poses on the built-in models, and the page's reading of
a packed Motion against the Motion it was packed from."""

import json
import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from support import synthetic_motion

from physanim.dynamics import body_poses
from physanim.models import list_models, load_model
from physanim.motion.packing import pack_motion, unpack_motion
from physanim.tasks import KINDS

FRONTEND = Path(__file__).resolve().parents[2] / "frontend"
SCRIPT = Path(__file__).resolve().parent / "page_logic.mjs"


@pytest.fixture(scope="module")
def node() -> str:
    found = shutil.which("node")
    if found is None:
        pytest.skip("node is not installed")
    if not (FRONTEND / "node_modules" / "three").is_dir():
        pytest.fail("frontend/node_modules is missing: run `npm ci` in frontend/")
    return found


def run_page(node: str, *args: str) -> dict:
    run = subprocess.run([node, str(SCRIPT), *args], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr[-3000:]
    return json.loads(run.stdout)


def test_frontend_node_tests(node):
    files = sorted(str(p.relative_to(FRONTEND)) for p in (FRONTEND / "tests").glob("*.test.js"))
    assert files, "no frontend tests found"
    run = subprocess.run([node, "--test", *files], cwd=FRONTEND, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]


def random_configuration(model, rng: np.random.Generator) -> np.ndarray:
    q = []
    for b in model.bodies:
        j = b.joint
        if j.type in ("revolute", "prismatic"):
            q.append(rng.uniform(-1.2, 1.2))
        elif j.type == "planar":
            q += [rng.uniform(-1, 1), rng.uniform(0, 1), rng.uniform(-math.pi, math.pi)]
        elif j.type in ("ball", "free"):
            quat = rng.normal(size=4)
            q += ([rng.uniform(-1, 1), rng.uniform(0, 1), rng.uniform(-1, 1)] if j.type == "free" else []) \
                + list(quat / np.linalg.norm(quat))
    return np.array(q)


@pytest.mark.parametrize("name", list_models())
def test_page_kinematics_agree_with_the_servers_body_poses(node, tmp_path, name):
    model = load_model(name)
    rng = np.random.default_rng(7)
    samples = np.array([random_configuration(model, rng) for _ in range(5)])
    (tmp_path / "model.json").write_text(model.model_dump_json())
    (tmp_path / "q.json").write_text(json.dumps(samples.tolist()))
    page = run_page(node, "poses", str(tmp_path / "model.json"), str(tmp_path / "q.json"))
    assert page["names"] == model.coordinate_names()
    expected = body_poses(model, samples)
    for k, poses in enumerate(page["poses"]):
        for body, (position, quaternion) in expected.items():
            assert np.allclose(poses[body]["position"], position[k], atol=1e-9), (name, body, k)
            q_page, q_server = np.array(poses[body]["quaternion"]), quaternion[k]
            assert min(np.abs(q_page - q_server).max(), np.abs(q_page + q_server).max()) < 1e-9, (name, body, k)


def test_a_packed_motion_reads_back_as_the_motion_in_the_page_and_in_python(node, tmp_path):
    motion = synthetic_motion()
    data = pack_motion(motion)
    (tmp_path / "m.packed").write_bytes(data)
    expected = {k: v for k, v in motion.items() if k != "solver_state"}
    for read in (run_page(node, "unpack", str(tmp_path / "m.packed")), unpack_motion(data)):
        assert read.keys() == expected.keys()
        assert read["times"] == expected["times"] and read["coordinates"] == expected["coordinates"]  # float64: exact
        for name in ("handles", "model", "solver", "validity", "kind"):
            assert read[name] == expected[name]
        assert np.allclose(read["bodies"]["a"]["position"], expected["bodies"]["a"]["position"], rtol=1e-7, atol=1e-7)
        assert np.allclose(read["forces"]["f"], expected["forces"]["f"], rtol=1e-7)
        assert np.allclose(read["contacts"]["toe"]["position"], expected["contacts"]["toe"]["position"], atol=1e-7)
        assert read["contacts"]["toe"]["body"] == "a"
    assert len(data) < len(json.dumps(expected)) / 2


def test_the_page_preloads_every_module_it_starts_with():
    html = (FRONTEND / "index.html").read_text()
    preloaded = set(re.findall(r'<link rel="modulepreload" href="([^"]+)">', html))
    sources = {f"/src/{p.name}" for p in (FRONTEND / "src").glob("*.js")} - {"/src/main.js"}
    assert {p for p in preloaded if p.startswith("/src/")} == sources
    for href in preloaded:
        assert (FRONTEND / href.lstrip("/")).is_file(), href


@pytest.mark.parametrize("name", ["pendulum", "hopper"])
def test_the_constraints_the_panel_places_are_valid_to_the_server(node, tmp_path, name):
    """The constraints panel builds a pose, a point target and an obstacle from the server's own spec
    schema (GET /api/tasks serves model_json_schema()); the server's validation takes all three, and
    each holds what the panel says: the figure's whole pose at the nearest knot, the body point clicked
    on the axes it moves along."""
    from physanim.tasks.spacetime import SpacetimeSpec

    model = load_model(name)
    names = model.coordinate_names()
    times = np.linspace(0.0, 1.0, 11)
    rng = np.random.default_rng(3)
    q = np.array([random_configuration(model, rng) for _ in range(2)])
    samples = q[0] + np.outer(times, q[1] - q[0])  # a straight line between two configurations
    poses = body_poses(model, samples)
    motion = {"kind": "spacetime", "times": times.tolist(),
              "coordinates": {n: samples[:, i].tolist() for i, n in enumerate(names)},
              "bodies": {b: {"position": p.tolist(), "quaternion": r.tolist()} for b, (p, r) in poses.items()}}
    start = {n: float(samples[0, i]) for i, n in enumerate(names)}
    spec = {"kind": "spacetime", "model": name, "phases": [{"name": "all", "steps": 10, "duration": 1.0}],
            "constraints": [{"type": "pose", "at": "start", "q": start}]}
    for k, data in enumerate((SpacetimeSpec.model_json_schema(), spec, motion)):
        (tmp_path / f"{k}.json").write_text(json.dumps(data))
    placed = run_page(node, "constraints", *(str(tmp_path / f"{k}.json") for k in range(3)))
    checked = SpacetimeSpec.model_validate({**spec, "constraints": [*spec["constraints"], *placed.values()]})
    pose, point, obstacle = checked.constraints[1:]
    assert pose.at == 0.5 and list(pose.q) == names  # 0.52 s: the knot at 0.5 s
    assert np.allclose(list(pose.q.values()), samples[5], atol=1e-4)
    assert point.body == next(iter(motion["bodies"])) and point.point == (0.01, -0.02, 0.03) and point.at == 0.5
    assert set(point.position) <= {"x", "y", "z"} and point.position
    if model.planar:
        assert "z" not in point.position  # a planar figure's point never leaves its plane
    assert (obstacle.x_min, obstacle.x_max, obstacle.height) == (0.3, 0.5, 0.1)


CURVE_SPECS = {
    "simulate": {"kind": "simulate", "model": "double_pendulum", "duration": 0.4, "dt": 0.002, "contact": False,
                 "controls": {"times": [0.0, 0.2, 0.4],
                              "values": {"shoulder_motor": [0, 1, 0], "elbow_motor": [1, 1, 1]}}},
    "inverse": {"kind": "inverse", "model": "pendulum",
                "trajectory": {"times": [0.0, 0.1, 0.2, 0.3], "values": {"hinge": [0.0, 0.1, 0.3, 0.2]}}},
    "hybrid": {"kind": "hybrid", "model": "double_pendulum", "times": [0.0, 0.2, 0.4], "dt": 0.002, "contact": False,
               "motion": {"shoulder": [0.0, 0.3, 0.1]}, "force": {"elbow": [0.0, 1.0, 0.0]}},
    "tracking": {"kind": "tracking", "duration": 0.4, "dt": 0.002, "objects": [
        {"type": "figure", "name": "arm", "model": "pendulum",
         "joints": {"hinge": {"keyframes": [{"time": 0.0, "value": [0.0]}, {"time": 0.2, "value": [0.5]},
                                            {"time": 0.4, "value": [0.1]}]}}}]},
}


def test_the_curve_editors_edits_make_specs_the_server_accepts(node, tmp_path):
    """The page's curve editor (curveedit.js) on the server's real schemas: it finds each declared series of a spec
    of each kind, and a point moved, added or deleted makes a spec the server takes, with that series changed so
    and the other series on the same times keeping their values."""
    from physanim import tasks

    def points_of(spec: dict, label: str) -> list[tuple[float, float]]:
        out = {}
        for s in spec.get("objects", []):
            for n, path in (s.get("joints") or {}).items():
                out[f"joints: {s['name']}.{n}"] = [(f["time"], f["value"][0]) for f in path["keyframes"]]
        for field in ("controls", "trajectory"):
            for n, v in (spec.get(field) or {}).get("values", {}).items():
                out[f"{field}: {n}"] = list(zip(spec[field]["times"], v, strict=True))
        for field in ("motion", "force"):
            for n, v in (spec.get(field) or {}).items():
                if isinstance(v, list):
                    out[f"{field}: {n}"] = list(zip(spec["times"], v, strict=True))
        return out[label]

    for kind, spec in CURVE_SPECS.items():
        (tmp_path / "schema.json").write_text(json.dumps(tasks.KINDS[kind].spec.model_json_schema()))
        (tmp_path / "spec.json").write_text(json.dumps(spec))
        found = run_page(node, "curves", str(tmp_path / "schema.json"), str(tmp_path / "spec.json"))
        assert found, kind
        for s in found:
            before = points_of(spec, s["label"])
            assert [tuple(p.values()) for p in s["points"]] == before
            mid = len(before) // 2
            for edit in ("moved", "added", "deleted"):
                tasks.parse_spec(s[edit])  # the server takes it
            moved = points_of(s["moved"], s["label"])
            assert moved[mid] == pytest.approx((before[mid][0] + 0.05, before[mid][1] + 0.25))
            assert moved[:mid] + moved[mid + 1:] == before[:mid] + before[mid + 1:]
            added = points_of(s["added"], s["label"])
            assert len(added) == len(before) + 1 and added[mid] == pytest.approx(
                ((before[mid - 1][0] + before[mid][0]) / 2, 0.5))
            deleted = points_of(s["deleted"], s["label"])
            assert deleted == before[:mid] + before[mid + 1:] or len(before) == 1
        if kind == "simulate":  # the other control on the same times keeps its value at the added time
            other = points_of(found[0]["added"], "controls: elbow_motor")
            assert [v for _, v in other] == [1, 1, 1, 1]


def test_the_sliders_over_the_scene_are_the_fields_the_server_marks(node, tmp_path):
    """The jump's schema marks its base mass and torque scales as scene sliders (models/fields.py scene_slider);
    the page finds exactly those, over the ranges the server states, and no other kind's schema gets one."""
    found = {}
    for kind, task in KINDS.items():
        (tmp_path / f"{kind}.json").write_text(json.dumps(task.spec.model_json_schema()))
        found[kind] = run_page(node, "sliders", str(tmp_path / f"{kind}.json"))
    assert {k: [s["path"] for s in v] for k, v in found.items() if v} == {"jump": ["base_mass_scale", "torque_scale"]}
    mass, torque = found["jump"]
    assert (mass["min"], mass["max"], mass["default"]) == (0.25, 4.0, 1.0)
    assert (torque["min"], torque["max"]) == (0.25, 3.0) and torque["step"] > 0

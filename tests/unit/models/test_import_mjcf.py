"""MJCF in: MuJoCo's suite models agree with MuJoCo, and physanim's built-ins come back from their own export."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from dynamics.helpers import assert_close, random_state

from physanim import dynamics as D
from physanim.models import list_models, load_model, to_mjcf
from physanim.models.importers import ModelImportError, import_model

mujoco = pytest.importorskip("mujoco")
suite = pytest.importorskip("dm_control.suite")

from .import_engines import FileMuJoCo  # noqa: E402

SUITE = Path(suite.__file__).parent


def _samples(model, seed: int, n: int = 3) -> list:
    rng = np.random.default_rng(seed)
    return [(*random_state(model, rng), rng.normal(size=model.nv)) for _ in range(n)]


@pytest.mark.parametrize("name", ["cartpole", "acrobot", "cheetah", "hopper", "walker", "humanoid"])
def test_a_suite_model_agrees_with_mujoco_on_the_same_file(name: str) -> None:
    path = SUITE / f"{name}.xml"
    imported = import_model("mjcf", path.read_text(), path=path)
    reference = FileMuJoCo(mujoco.MjModel.from_xml_path(str(path)), imported)
    model = imported.model
    for q, v, a in _samples(model, 3):
        assert_close(D.mass_matrix(model, q), reference.mass_matrix(q), 1e-8)
        assert_close(D.inverse_dynamics(model, q, v, a), reference.inverse(q, v, a), 1e-8)


def test_the_humanoid_stands_up_in_y_and_says_what_it_left_out() -> None:
    path = SUITE / "humanoid.xml"
    imported = import_model("mjcf", path.read_text(), path=path)
    model = imported.model
    assert model.gravity == pytest.approx((0.0, -9.81, 0.0))
    head = D.body_poses(model, model.neutral_configuration())["head"][0]
    assert head[1] > 0.15 and abs(head[2]) < 1e-9  # above the torso's origin, along y
    text = "\n".join(imported.warnings)
    for said in ("armature", "free joint 'root' starts at the origin", "cameras", "lights"):
        assert said in text
    assert {c.name for b in model.bodies for c in b.contacts} >= {"right_foot_foot0", "left_foot_foot0"}
    assert model.body("lower_waist.abdomen_z").massless  # two joints on one body: a massless link between


def test_a_planar_suite_model_is_planar() -> None:
    path = SUITE / "cheetah.xml"
    imported = import_model("mjcf", path.read_text(), path=path)
    model = imported.model
    assert model.planar and model.nv == 9 and len(model.actuators) == 6
    root = model.bodies[0]
    assert root.name == "torso" and root.joint.type == "planar" and root.parent is None  # a floating base
    assert imported.coordinates["rootz"] == "torso_y" and imported.zeros["rootz"] == pytest.approx(-0.7)
    assert imported.signs["rooty"] == -1.0  # MuJoCo's pitch about y is a turn about -z in physanim's axes


def _names_map(ours: list[str], theirs: list[str]) -> np.ndarray:
    """P with x_theirs = P x_ours, by name."""
    P = np.zeros((len(theirs), len(ours)))
    for i, n in enumerate(theirs):
        P[i, ours.index(n)] = 1.0
    return P


@pytest.mark.parametrize("name", list_models())
def test_a_builtin_comes_back_from_its_export(name: str) -> None:
    original = load_model(name)
    back = import_model("mjcf", to_mjcf(original)).model
    assert sorted(back.coordinate_names()) == sorted(original.coordinate_names())
    assert [b.name for b in back.bodies if not b.massless] == [b.name for b in original.bodies if not b.massless] \
        or {b.name for b in back.bodies} == {b.name for b in original.bodies}
    assert back.planar == original.planar and back.gravity == original.gravity
    Pq = _names_map(original.coordinate_names(), back.coordinate_names())
    Pv = _names_map(original.velocity_names(), back.velocity_names())
    for q, v, a in _samples(original, 5):
        assert_close(D.mass_matrix(back, Pq @ q), Pv @ D.mass_matrix(original, q) @ Pv.T, 1e-12)
        assert_close(D.inverse_dynamics(back, Pq @ q, Pv @ v, Pv @ a), Pv @ D.inverse_dynamics(original, q, v, a),
                     1e-12)
    assert {(c.name, c.position) for b in back.bodies for c in b.contacts} == \
        {(c.name, c.position) for b in original.bodies for c in b.contacts}
    assert [(a.name, a.joint, a.dof, a.gear, a.lower, a.upper) for a in back.actuators] == \
        [(a.name, a.joint, a.dof, a.gear, a.lower, a.upper) for a in original.actuators]


def test_truncated_xml_names_the_line() -> None:
    text = to_mjcf(load_model("double_pendulum"))
    with pytest.raises(ModelImportError, match="line"):
        import_model("mjcf", text[: len(text) // 2])


def test_an_unknown_joint_type_names_the_element() -> None:
    text = to_mjcf(load_model("double_pendulum")).replace('type="hinge"', 'type="twist"', 1)
    with pytest.raises(ModelImportError, match="joint") as caught:
        import_model("mjcf", text)
    assert "twist" in str(caught.value) or "line" in str(caught.value)


def test_a_file_over_the_limit_is_refused() -> None:
    with pytest.raises(ModelImportError, match="bytes"):
        import_model("mjcf", "<mujoco>" + " " * (3 * 1024 * 1024) + "</mujoco>")


def test_a_motor_on_a_ball_joint_turns_about_the_same_axis_after_the_turn() -> None:
    text = """<mujoco><worldbody><body name="b" pos="0 0 1"><joint name="j" type="ball"/>
      <geom type="box" size="0.1 0.2 0.3" mass="1"/></body></worldbody>
      <actuator><motor name="about_y" joint="j" gear="0 2 0 0 0 0"/><motor name="about_z" joint="j" gear="0 0 3 0 0 0"/>
      </actuator></mujoco>"""
    imported = import_model("mjcf", text)
    model = imported.model
    # the file's y is physanim's -z and its z is physanim's y (docs/models.md)
    assert [(a.name, a.dof, a.gear) for a in model.actuators] == [("about_y", 2, -2.0), ("about_z", 1, 3.0)]
    m = mujoco.MjModel.from_xml_string(text)
    reference = FileMuJoCo(m, imported)
    d = reference.d
    for q, v, _ in _samples(model, 9):
        qpos, T, _ = reference.state(q, v)
        d.qpos[:], d.qvel[:], d.ctrl[:] = qpos, T @ v, [0.7, -0.4]
        mujoco.mj_forward(m, d)
        ours = np.zeros(3)
        for a, u in zip(model.actuators, [0.7, -0.4], strict=True):
            ours[a.dof] += a.gear * u
        assert_close(ours, T.T @ d.qfrc_actuator, 1e-12)


def test_a_stored_name_goes_inline_in_specs_that_keep_model_names() -> None:
    from pydantic import TypeAdapter

    from physanim.models.library import use_stored_models
    from physanim.tasks import TaskSpec

    stored = load_model("pendulum").model_copy(update={"name": "my_pendulum"})
    use_stored_models(lambda name: stored if name == "my_pendulum" else None)
    try:
        spec = TypeAdapter(TaskSpec).validate_python({
            "kind": "spacetime", "model": "my_pendulum", "phases": [{"name": "swing", "steps": 20, "duration": 1.0}],
            "constraints": [{"type": "pose", "name": "up", "at": "end", "q": {"hinge": 3.0}}]})
        simulate = TypeAdapter(TaskSpec).validate_python({"kind": "simulate", "model": "my_pendulum"})
    finally:
        use_stored_models(None)
    assert spec.model == stored and spec.model_dump(mode="json")["model"]["name"] == "my_pendulum"
    assert simulate.model == stored and simulate.model_dump(mode="json")["model"]["name"] == "my_pendulum"
    with pytest.raises(ValueError, match="no built-in model named 'my_pendulum' and no stored one"):
        TypeAdapter(TaskSpec).validate_python({"kind": "simulate", "model": "my_pendulum"})

"""3D control graphs: the heading-frame sensors against exact values, a ball joint's PD against the exact log map
and a short simulation, and the bad inputs (3D laws on a planar model, a ball law on a hinge, unknown bodies)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from pydantic import ValidationError
from scipy.spatial.transform import Rotation

from physanim.control.graph.compile import log_rotation, target_rotation
from physanim.control.graph.expressions import parse_number
from physanim.control.graph.presets import preset
from physanim.control.graph.scenario import run
from physanim.control.graph.sensors import Sensors
from physanim.dynamics import Figure
from physanim.models import load_model
from physanim.simulation import ArticulatedPlant
from physanim.tasks import parse_spec


def quaternion(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """[w, x, y, z] of Ry(yaw) Rz(pitch) Rx(roll)."""
    x, y, z, w = Rotation.from_euler("YZX", [yaw, pitch, roll]).as_quat()
    return np.array([w, x, y, z])


def sensor_function(model_name: str, expressions: list[str]) -> tuple[ca.Function, Figure]:
    figure = Figure.of(load_model(model_name))
    plant = ArticulatedPlant(figure, figure.model.ground)
    q, v = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv)
    sensors = Sensors(plant, q, v, ca.SX(0), ca.SX(0), {})
    return ca.Function("s", [q, v], [ca.vertcat(*[sensors.evaluate(parse_number(e)) for e in expressions])]), figure


def test_roll_pitch_yaw_and_heading_frame_velocities_of_a_known_pose() -> None:
    yaw, pitch, roll = 0.7, -0.3, 0.2
    f, figure = sensor_function("humanoid", ["yaw(pelvis)", "pitch(pelvis)", "roll(pelvis)", "yaw(torso)",
                                             "facing", "com_vx", "com_vz", "com_vy", "vx(pelvis)", "vz(pelvis)",
                                             "roll_rate(pelvis)", "yaw_rate(pelvis)"])
    q = figure.neutral_configuration()
    c = list(figure.coordinates)
    q[c.index("root_y")] = 1.5
    q[c.index("root_qw"):c.index("root_qw") + 4] = quaternion(yaw, pitch, roll)
    R = Rotation.from_euler("YZX", [yaw, pitch, roll]).as_matrix()
    world = np.array([1.0, 0.25, -0.5])  # a pure translation: every body, and the centre of mass, moves at it
    v = np.zeros(figure.nv)
    v[0:3] = R.T @ world  # the free joint's linear velocity is in the pelvis's frame
    out = np.array(f(q, v)).ravel()
    assert out[:5] == pytest.approx([yaw, pitch, roll, yaw, yaw], abs=1e-12)
    # the heading frame Ry(yaw): its x axis (cos yaw, 0, -sin yaw), its z axis (sin yaw, 0, cos yaw)
    forward = world @ np.array([np.cos(yaw), 0.0, -np.sin(yaw)])
    lateral = world @ np.array([np.sin(yaw), 0.0, np.cos(yaw)])
    assert out[5:10] == pytest.approx([forward, lateral, 0.25, forward, lateral], abs=1e-12)
    assert out[10:12] == pytest.approx([0.0, 0.0], abs=1e-12)
    # a spin about the world's vertical at 0.4 rad/s: the yaw rate is 0.4, the roll rate 0
    v[:] = 0.0
    v[3:6] = R.T @ np.array([0.0, 0.4, 0.0])
    assert np.array(f(q, v)).ravel()[10:12] == pytest.approx([0.0, 0.4], abs=1e-12)


def test_angular_velocities_down_the_tree_are_the_rate_of_the_rotation() -> None:
    figure = Figure.of(load_model("humanoid"))
    plant = ArticulatedPlant(figure, figure.model.ground)
    q, v = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv)
    sensors = Sensors(plant, q, v, ca.SX(0), ca.SX(0), {})
    chain = ca.Function("chain", [q, v], [ca.horzcat(*[sensors.angular_velocity(b) for b in figure.bodies])])
    frames = [figure.frame_function(b) for b in figure.bodies]
    rng = np.random.default_rng(5)
    for _ in range(3):
        q0 = figure.normalized(figure.neutral_configuration() + rng.normal(0, 0.5, figure.nq))
        v0 = rng.normal(0, 1.0, figure.nv)
        exact = np.column_stack([np.array(f(q0, v0)[1]).ravel() for f in frames])  # vee(R' R^T)
        assert np.array(chain(q0, v0)) == pytest.approx(exact, abs=1e-9)


def test_planar_models_read_as_before() -> None:
    f, figure = sensor_function("biped", ["pitch(torso)", "com_vx", "x(torso)"])
    q, v = figure.neutral_configuration(), np.zeros(figure.nv)
    c = list(figure.coordinates)
    q[c.index("base_theta")], q[c.index("base_x")] = 2.5, 0.3  # beyond pi/2: the planar pitch is the full angle
    v[list(figure.velocities).index("base_x")] = 0.8
    out = np.array(f(q, v)).ravel()
    assert out[0] == pytest.approx(2.5, abs=1e-12) and out[1] == pytest.approx(0.8, abs=1e-12)
    assert out[2] == pytest.approx(0.3, abs=1e-12)


def test_the_log_map_and_the_target_convention() -> None:
    for angles in ([0.3, 0.0, 0.0], [0.0, 0.2, 0.0], [0.4, -0.3, 0.5], [1.2, 0.7, -2.0]):
        R = np.array(ca.DM(target_rotation(*map(ca.SX, angles))))
        assert R == pytest.approx(Rotation.from_euler("ZXY", angles).as_matrix(), abs=1e-12)  # Rz Rx Ry
        assert np.array(ca.DM(log_rotation(ca.SX(R)))).ravel() == pytest.approx(
            Rotation.from_matrix(R).as_rotvec(), abs=1e-9)


# a 2 kg bar hanging from a ball joint 2 m above the floor, three motors on it (inertia enough for kd dt / I < 1)
PENDULUM = {
    "name": "ball_pendulum", "planar": False,
    "bodies": [{"name": "bar", "joint": {"name": "shoulder", "type": "ball", "position": [0, 2, 0]}, "mass": 2.0,
                "com": [0, -0.3, 0], "inertia": [0.06, 0.06, 0.06]}],
    "actuators": [{"name": f"shoulder_{a}", "joint": "shoulder", "dof": k, "lower": -500, "upper": 500}
                  for k, a in enumerate("xyz")],
}


def pendulum(law: dict, duration: float) -> tuple[np.ndarray, np.ndarray]:
    spec = parse_spec({"kind": "control_graph", "model": PENDULUM, "duration": duration,
                       "graph": {"states": [{"name": "hold", "laws": [law]}]}})
    result = run(spec)
    assert result.status == "succeeded", result.message
    return result.x[:, :4], result.y[:, :3]  # the quaternion [w, x, y, z], the applied torques (child frame)


def rotation_of(wxyz: np.ndarray) -> Rotation:
    return Rotation.from_quat([*wxyz[1:], wxyz[0]])


def test_a_ball_pd_pushes_toward_its_target_and_gets_there() -> None:
    kp, kd = 400.0, 40.0
    law = {"type": "ball_pd", "joint": "shoulder", "target": {"sagittal": 0.5, "coronal": -0.3, "twist": 0.4},
           "kp": kp, "kd": kd}
    quat, torque = pendulum(law, 2.0)
    target = Rotation.from_euler("ZXY", [0.5, -0.3, 0.4])
    # the first step's torque is exactly kp log(R_d) (at rest, hanging straight): the axis of the turn to do
    assert torque[0] == pytest.approx(kp * target.as_rotvec(), abs=1e-9)
    # and it gets there: 2 s later within what gravity bends it away (m g l / kp = 2 * 9.81 * 0.3 / 400 rad)
    miss = (rotation_of(quat[-1]).inv() * target).magnitude()
    assert miss < 2 * 9.81 * 0.3 / kp + 1e-3
    assert (rotation_of(quat[0]).inv() * target).magnitude() == pytest.approx(np.linalg.norm(target.as_rotvec()))


def test_a_ball_pd_in_the_heading_frame_holds_the_world_orientation_turned_by_the_heading() -> None:
    law = {"type": "ball_pd", "joint": "shoulder", "frame": "heading", "heading": 0.6,
           "target": {"sagittal": 0.3}, "kp": 400.0, "kd": 40.0}
    quat, _ = pendulum(law, 2.0)
    target = Rotation.from_euler("YZ", [0.6, 0.3])  # Ry(heading) Rz(sagittal): the world orientation
    assert (rotation_of(quat[-1]).inv() * target).magnitude() < 2 * 9.81 * 0.3 / 400.0 + 1e-3


def errors(spec: dict) -> dict[str, str]:
    with pytest.raises(ValidationError) as caught:
        parse_spec(spec)
    return {".".join(str(p) for p in e["loc"][1:]): e["msg"] for e in caught.value.errors()}


def test_3d_laws_on_a_planar_model_are_errors_naming_the_law() -> None:
    graph = preset("simbicon_walk")
    graph["states"][0]["laws"].append({"type": "ball_pd", "joint": "hip_l", "target": {"sagittal": 0.2}})
    graph["states"][1]["laws"].append({"type": "attitude_3d", "body": "torso", "joint": "hip_r"})
    graph["states"][2]["transitions"][0]["condition"] = "roll(torso) > 0.1"
    found = errors({"kind": "control_graph", "graph": graph})
    assert "a ball_pd law needs a 3D model" in found["graph.states.0.laws.6.ball_pd"]
    assert "an attitude_3d law needs a 3D model" in found["graph.states.1.laws.6.attitude_3d"]
    assert "roll() at column 1 is a sensor of 3D models; this model is planar" in \
        found["graph.states.2.transitions.0.condition"]


def test_a_ball_law_on_a_hinge_a_hinge_law_on_a_ball_and_unknown_bodies_are_errors_where_written() -> None:
    graph = preset("humanoid_walk")
    graph["states"][0]["laws"][0]["joint"] = "knee_l"  # ball_pd on a hinge
    graph["states"][0]["laws"][1]["joint"] = "hip_l"  # pd on a ball joint
    graph["states"][0]["laws"][0]["balance"]["reference"] = "shoe"
    graph["states"][1]["transitions"][0]["condition"] = "yaw(neck) > 0"
    graph["states"][2]["laws"][-1]["compensate"] = ["hip_q"]
    found = errors({"kind": "control_graph", "model": "humanoid", "graph": graph})
    assert len(found) == 5
    assert "'knee_l' is a 1-DOF joint, not a ball joint: use a pd law" in found["graph.states.0.laws.0.ball_pd.joint"]
    assert "'hip_l' is a ball joint (3 DOF): use a ball_pd law" in found["graph.states.0.laws.1.pd.joint"]
    assert "'shoe' is not a body of this model" in found["graph.states.0.laws.0.ball_pd.balance.reference"]
    assert "'neck' at column 5 is not a body of this model" in found["graph.states.1.transitions.0.condition"]
    assert "'hip_q' is not an actuated joint" in found["graph.states.2.laws.10.attitude_3d.compensate"]


def test_an_attitude_servo_through_joints_that_do_not_hang_from_its_body_is_an_error() -> None:
    graph = preset("humanoid_walk")
    graph["states"][0]["laws"][-1]["body"] = "torso"  # the stance hip and the swing hip hang from the pelvis
    found = errors({"kind": "control_graph", "model": "humanoid", "graph": graph})
    assert list(found) == ["graph.states.0.laws.10.attitude_3d"]
    assert "'hip_r', 'hip_l', 'waist' do not hang from 'torso'" in found["graph.states.0.laws.10.attitude_3d"]
    assert "joints on 'torso': neck, shoulder_l, shoulder_r" in found["graph.states.0.laws.10.attitude_3d"]


def test_3d_foot_placement_swings_the_leg_toward_the_raibert_point_in_both_directions() -> None:
    """Standing straight and moving at (vx, vz) = (1.0, 0.5) m/s: the leg is vertical and not turning, so the first
    torque is exactly kp asin(x_f / L) about z and -kp asin(z_f / L) about x, in the thigh's frame (its rates: 0)."""
    kp, T, k, speed, width = 150.0, 0.4, 0.1, 0.6, 0.05
    law = {"type": "foot_placement_3d", "joint": "hip_l", "foot": "heel_l_in", "speed": speed, "width": width,
           "stance_time": T, "gain": k, "kp": kp, "kd": 10.0}
    spec = parse_spec({"kind": "control_graph", "model": "humanoid", "duration": 0.001, "q0": {"root_y": 1.2},
                       "v0": {"root_vx": 1.0, "root_vz": 0.5},
                       "graph": {"states": [{"name": "swing", "laws": [law]}]}})
    result = run(spec)
    figure = Figure.of(spec.model)
    u = result.y[0, :figure.nu]
    torque = np.array([u[list(figure.actuators).index(f"hip_l_{a}")] for a in "xyz"])
    points = figure.contact_function()(result.x[0, :figure.nq], result.x[0, figure.nq:figure.nq + figure.nv])[0]
    hip = np.array([0.0, 1.2 - 0.05, -0.1])
    L = float(np.linalg.norm(np.array(points)[:, list(figure.contacts).index("heel_l_in")] - hip))
    x_f, z_f = 1.0 * T / 2 + k * (1.0 - speed), width + 0.5 * T / 2 + k * 0.5
    # the heel sits 6 cm behind and 4 cm inside the ankle: the leg's angles are not zero at rest
    heel = np.array(points)[:, list(figure.contacts).index("heel_l_in")] - hip
    forward, sideways = np.arctan2(heel[0], -heel[1]), np.arctan2(heel[2], -heel[1])
    expected = [-kp * (np.arcsin(z_f / L) - sideways), 0.0, kp * (np.arcsin(x_f / L) - forward)]
    assert torque == pytest.approx(expected, abs=1e-6)
    assert torque[2] > 0 and torque[0] < 0  # forward (about +z) and to the right (about -x)

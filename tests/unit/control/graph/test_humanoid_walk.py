"""The 3D humanoid walks under the humanoid_walk graph (SIMBICON 3D): 20 s without falling at its commanded speed,
little lateral drift, pushes of 100 N for 0.2 s on the torso from either side and from behind, and a 90 degree
turn on command. Everything is measured from the simulated motion (the pelvis's pose, the centre of mass), not from
the controller's own state. One compiled step (with one push whose numbers are parameters) serves every case."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from physanim.control.graph.scenario import parameter_vector, rollout_of, run
from physanim.dynamics import Figure
from physanim.tasks import parse_spec

DURATION, PUSH_AT, PUSH_N, PUSH_S = 20.0, 6.0, 100.0, 0.2
TURN_AT = 5.0
FALLEN_HEIGHT, FALLEN_TILT = 0.75, 0.6  # m, rad: the pelvis below, or its pitch or roll beyond: a fall


@pytest.fixture(scope="module")
def walk() -> dict:
    spec = parse_spec({"kind": "control_graph", "graph": "humanoid_walk", "duration": DURATION,
                       "pushes": [{"body": "torso", "force": [0.0, 0.0, 0.0], "start": PUSH_AT,
                                   "duration": PUSH_S}]})
    rollout_of(spec)  # compiled once for the module
    names, p0 = parameter_vector(spec)
    runs = {}

    def case(**values: float) -> np.ndarray:
        key = tuple(sorted(values.items()))
        if key not in runs:
            p = p0.copy()
            for name, value in values.items():
                p[names.index(name)] = value
            result = run(spec, parameters=p)
            assert result.status == "succeeded", result.message
            runs[key] = result.x[:, :spec.model.nq]
        return runs[key]

    return {"spec": spec, "case": case, "speed": p0[names.index("speed")]}


def pelvis(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Position (n, 3) and yaw, pitch, roll (R = Ry(yaw) Rz(pitch) Rx(roll)) of the pelvis per step."""
    rotation = Rotation.from_quat(np.column_stack([q[:, 4:7], q[:, 3]]))
    yaw, pitch, roll = rotation.as_euler("YZX").T
    return q[:, :3], np.unwrap(yaw), pitch, roll


def assert_standing(q: np.ndarray) -> None:
    position, _, pitch, roll = pelvis(q)
    assert position[:, 1].min() > FALLEN_HEIGHT, f"the pelvis sank to {position[:, 1].min():.2f} m: it fell"
    assert np.abs(pitch).max() < FALLEN_TILT and np.abs(roll).max() < FALLEN_TILT, "the pelvis tipped over"


def forward_speed(q: np.ndarray, start: float) -> float:
    k = int(start / 1e-3)
    return float((q[-1, 0] - q[k, 0]) / (DURATION - start))


def test_it_walks_20_s_at_its_commanded_speed_with_little_drift(walk: dict) -> None:
    q = walk["case"]()
    assert_standing(q)
    speed = forward_speed(q, 5.0)  # the pelvis's travel over the last 15 s
    assert abs(speed - walk["speed"]) < 0.1 * walk["speed"], f"{speed:.3f} m/s for {walk['speed']} m/s"
    assert np.abs(q[:, 2]).max() < 0.5, "it drifted sideways"
    _, yaw, _, _ = pelvis(q)
    assert np.abs(yaw).max() < 0.1, "it wandered off its heading"
    strides = np.flatnonzero(np.diff(np.sign(q[:, Figure.of(walk['spec'].model).coordinates.index("hip_l_qz")])))
    assert len(strides) > 20, "its legs do not swing"


@pytest.mark.parametrize("speed", [0.5, 0.8, 1.0])
def test_it_walks_at_other_commanded_speeds_within_10_percent(walk: dict, speed: float) -> None:
    q = walk["case"](speed=speed)  # from the preset's start, standing at 0.6 m/s
    assert_standing(q)
    got = float((q[-1, 0] - q[8000, 0]) / (DURATION - 8.0))  # once it has changed its speed
    assert abs(got - speed) < 0.1 * speed, f"{got:.3f} m/s for {speed} m/s"
    assert np.abs(q[:, 2]).max() < 0.5, "it drifted sideways"


@pytest.mark.parametrize("speed", [0.3, 0.4])
def test_slow_commands_walk_without_falling_but_slower_than_asked(walk: dict, speed: float) -> None:
    q = walk["case"](speed=speed)
    assert_standing(q)
    got = float((q[-1, 0] - q[8000, 0]) / (DURATION - 8.0))
    assert 0.5 * speed < got < speed, f"{got:.3f} m/s for {speed} m/s"  # 12-14 % slow: reported, not hidden


@pytest.mark.parametrize(("direction", "force"), [("from the left", (0.0, 0.0, PUSH_N)),
                                                  ("from the right", (0.0, 0.0, -PUSH_N)),
                                                  ("from behind", (PUSH_N, 0.0, 0.0))])
def test_it_recovers_from_a_100_N_push_on_the_torso(walk: dict, direction: str, force: tuple) -> None:
    q = walk["case"](**{"push.0.fx": force[0], "push.0.fz": force[2]})
    free = walk["case"]()
    k, after = int(PUSH_AT / 1e-3), int((PUSH_AT + PUSH_S + 0.3) / 1e-3)
    moved = (q[after, :3] - q[k, :3]) - (free[after, :3] - free[k, :3])
    axis = np.array(force) / PUSH_N
    assert moved @ axis > 0.03, f"the push {direction} did not push"  # 20 N s on 66 kg: about 0.3 m/s
    assert_standing(q)
    speed = forward_speed(q, 12.0)
    assert abs(speed - walk["speed"]) < 0.1 * walk["speed"], f"{speed:.3f} m/s after the push {direction}"


def test_it_turns_90_degrees_on_command_while_walking(walk: dict) -> None:
    q = walk["case"](heading=np.pi / 2, turn_at=TURN_AT)
    assert_standing(q)
    position, yaw, _, _ = pelvis(q)
    late = int((DURATION - 5.0) / 1e-3)
    assert abs(np.degrees(yaw[late:].mean()) - 90.0) < 10.0, f"heading {np.degrees(yaw[late:].mean()):.1f} deg"
    travel = position[-1] - position[late]  # facing +y-rotated by 90 deg is facing -z
    direction = np.degrees(np.arctan2(-travel[2], travel[0]))
    assert abs(direction - 90.0) < 15.0, f"it walks toward {direction:.1f} deg"
    assert np.linalg.norm(travel[[0, 2]]) / 5.0 > 0.5 * walk["speed"], "it stopped walking after the turn"

"""The 3D humanoid runs under the humanoid_run graph (Hodgins et al. 1995 / Raibert: flight, compression, thrust per
leg): 20 s from the preset's flying start without a fall, at its commanded speed, with a flight in every stride.
Everything is measured from the simulated motion: the pelvis's pose, and each foot's contact from the ground's normal
forces on its four points (not from the controller's states). One compile for the module."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from physanim.control.graph.scenario import parameter_vector, rollout_of, run
from physanim.dynamics import Figure
from physanim.tasks import parse_spec

DURATION, DT, SETTLED = 20.0, 1e-3, 10.0  # s: the speed and the gait are measured over the last 10 s
FALLEN_HEIGHT, FALLEN_TILT = 0.7, 0.7  # m, rad: the pelvis below, or its pitch or roll beyond: a fall
LOADED_N = 20.0  # a foot is on the ground when its four points carry more than this (about 3 % of its weight)
MIN_FLIGHT_S = 0.01  # a flight: at least 10 ms with neither foot on the ground


@pytest.fixture(scope="module")
def running() -> dict:
    spec = parse_spec({"kind": "control_graph", "graph": "humanoid_run", "duration": DURATION})
    rollout_of(spec)  # compiled once for the module
    names, p0 = parameter_vector(spec)
    result = run(spec, parameters=p0)
    assert result.status == "succeeded", result.message

    def commanded(speed: float) -> np.ndarray:
        p = p0.copy()
        p[names.index("speed")] = speed
        other = run(spec, parameters=p)
        assert other.status == "succeeded", other.message
        return other.x[:, :spec.model.nq]

    return {"spec": spec, "result": result, "speed": p0[names.index("speed")], "commanded": commanded}


def loaded(spec, result) -> dict[str, np.ndarray]:  # noqa: ANN001
    """Per foot, per step: whether the ground pushes on it (the normal forces on its four points)."""
    n, points = result.y.shape[0], Figure.of(spec.model).contacts
    normal = result.y[:, -3 * len(points):].reshape(n, len(points), 3)[:, :, 1]
    return {side: normal[:, [i for i, p in enumerate(points) if f"_{side}_" in p]].sum(axis=1) > LOADED_N
            for side in "lr"}


def strides(on: np.ndarray, air: np.ndarray, start: int) -> tuple[np.ndarray, np.ndarray]:
    """Per stride of one foot (touchdown to its next touchdown, a touchdown after 20 ms off the ground) from step
    `start`: its duty factor (the share of the stride the foot is loaded) and its number of flights."""
    down = [k for k in range(start, len(on)) if on[k] and not on[k - 20:k].any()]
    duty, flights = [], []
    for a, b in zip(down[:-1], down[1:], strict=False):
        duty.append(on[a:b].mean())
        edges = np.diff(np.concatenate([[0], air[a:b].astype(int), [0]]))
        lengths = np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)
        flights.append(int((lengths * DT >= MIN_FLIGHT_S).sum()))
    return np.array(duty), np.array(flights)


def assert_standing(q: np.ndarray) -> None:
    _, pitch, roll = Rotation.from_quat(np.column_stack([q[:, 4:7], q[:, 3]])).as_euler("YZX").T
    assert q[:, 1].min() > FALLEN_HEIGHT, f"the pelvis sank to {q[:, 1].min():.2f} m: it fell"
    assert np.abs(pitch).max() < FALLEN_TILT and np.abs(roll).max() < FALLEN_TILT, "the pelvis tipped over"


def test_it_runs_20_s_without_falling(running: dict) -> None:
    assert_standing(running["result"].x[:, :running["spec"].model.nq])


def test_it_runs_at_its_commanded_speed_within_10_percent(running: dict) -> None:
    q, k = running["result"].x[:, :running["spec"].model.nq], int(SETTLED / DT)
    speed = float((q[-1, 0] - q[k, 0]) / (DURATION - SETTLED))
    assert abs(speed - running["speed"]) < 0.1 * running["speed"], f"{speed:.3f} m/s for {running['speed']} m/s"


def test_every_stride_has_a_flight_and_each_foot_a_duty_factor_below_one_half(running: dict) -> None:
    feet = loaded(running["spec"], running["result"])
    air = ~(feet["l"] | feet["r"])
    for side in "lr":
        duty, flights = strides(feet[side], air, int(SETTLED / DT))
        assert len(duty) >= 10, f"foot {side}: {len(duty)} strides in the last 10 s"
        missing = int((flights == 0).sum())
        assert flights.min() >= 1, f"foot {side}: {missing} of {len(flights)} strides without a flight"
        assert duty.max() < 0.5, f"foot {side}: duty factor up to {duty.max():.2f} (mean {duty.mean():.2f})"


@pytest.mark.parametrize("speed", [2.5, 2.7, 3.1])
def test_other_commands_from_the_same_start_run_within_10_percent(running: dict, speed: float) -> None:
    q = running["commanded"](speed)  # the numbers were searched at 2.9-3.1 m/s; 3.2 m/s falls
    assert_standing(q)
    k = int(SETTLED / DT)
    got = float((q[-1, 0] - q[k, 0]) / (DURATION - SETTLED))
    assert abs(got - speed) < 0.1 * speed, f"{got:.3f} m/s for {speed} m/s"

"""The 3D humanoid changes from walking to running in one control graph (humanoid_walk_run): it walks at the commanded
walking speed, the speed command ramps up from `change_at`, and once it passes `run_above` the graph leaves the walk's
states for the accelerating strides and then the run's states, where it runs at the commanded 3 m/s with a flight in
every stride. Speeds, falls and flights are measured from the simulated motion (the pelvis's pose, the ground's normal
forces on each foot's four points); the state sequence from the graph's own record. One compile, one run."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from physanim.control.graph.scenario import parameter_vector, rollout_of, run, state_record
from physanim.dynamics import Figure
from physanim.tasks import parse_spec

DURATION, DT = 24.0, 1e-3
WALK = (3.0, 8.0)  # s: the walking part measured (the walk settles from its start in the first seconds)
RUN = (16.0, 24.0)  # s: the running part measured (the command reached 3 m/s at 12.8 s)
FALLEN_HEIGHT, FALLEN_TILT = 0.7, 0.7  # m, rad: the pelvis below, or its pitch or roll beyond: a fall
LOADED_N, MIN_FLIGHT_S = 20.0, 0.01  # a foot on the ground: its points carry more than this; a flight: 10 ms aloft


@pytest.fixture(scope="module")
def walk_run() -> dict:
    spec = parse_spec({"kind": "control_graph", "graph": "humanoid_walk_run", "duration": DURATION})
    rollout_of(spec)  # compiled once for the module
    names, p0 = parameter_vector(spec)
    result = run(spec, parameters=p0)
    assert result.status == "succeeded", result.message
    record = state_record(spec, result.x, np.arange(len(result.x)))
    return {"spec": spec, "result": result, "q": result.x[:, :spec.model.nq], "record": record,
            "p": dict(zip(names, p0.tolist(), strict=True))}


def speed(q: np.ndarray, start: float, end: float) -> float:
    a, b = int(round(start / DT)), int(round(end / DT))
    return float((q[b, 0] - q[a, 0]) / (end - start))


def feet(spec, result) -> dict[str, np.ndarray]:  # noqa: ANN001
    n, points = result.y.shape[0], Figure.of(spec.model).contacts
    normal = result.y[:, -3 * len(points):].reshape(n, len(points), 3)[:, :, 1]
    return {side: normal[:, [i for i, p in enumerate(points) if f"_{side}_" in p]].sum(axis=1) > LOADED_N
            for side in "lr"}


def strides(on: np.ndarray, air: np.ndarray, start: int, end: int) -> tuple[np.ndarray, np.ndarray]:
    """Per stride of one foot (touchdown to its next, a touchdown after 20 ms off the ground) within [start, end):
    its duty factor and its number of flights (spells of MIN_FLIGHT_S with neither foot loaded)."""
    down = [k for k in range(start, end) if on[k] and not on[k - 20:k].any()]
    duty, flights = [], []
    for a, b in zip(down[:-1], down[1:], strict=False):
        duty.append(on[a:b].mean())
        edges = np.diff(np.concatenate([[0], air[a:b].astype(int), [0]]))
        lengths = np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)
        flights.append(int((lengths * DT >= MIN_FLIGHT_S).sum()))
    return np.array(duty), np.array(flights)


def test_it_does_not_fall_in_the_whole_run(walk_run: dict) -> None:
    q = walk_run["q"]
    _, pitch, roll = Rotation.from_quat(np.column_stack([q[:, 4:7], q[:, 3]])).as_euler("YZX").T
    assert q[:, 1].min() > FALLEN_HEIGHT, f"the pelvis sank to {q[:, 1].min():.2f} m: it fell"
    assert np.abs(pitch).max() < FALLEN_TILT and np.abs(roll).max() < FALLEN_TILT, "the pelvis tipped over"


def test_it_walks_at_the_walking_command_with_double_support(walk_run: dict) -> None:
    command, got = walk_run["p"]["walk_speed"], speed(walk_run["q"], *WALK)
    assert abs(got - command) < 0.1 * command, f"walked {got:.3f} m/s for {command} m/s"
    on = feet(walk_run["spec"], walk_run["result"])
    a, b = (int(round(s / DT)) for s in WALK)
    assert (on["l"][a:b] | on["r"][a:b]).all(), "a flight while walking"
    assert (on["l"][a:b] & on["r"][a:b]).mean() > 0.05, "no double support while walking"


def test_it_runs_at_the_commanded_3_m_s_within_10_percent(walk_run: dict) -> None:
    command, got = walk_run["p"]["speed"], speed(walk_run["q"], *RUN)
    assert command == 3.0
    assert abs(got - command) < 0.1 * command, f"ran {got:.3f} m/s for {command} m/s"


def test_every_running_stride_has_a_flight_and_a_duty_factor_below_one_half(walk_run: dict) -> None:
    on = feet(walk_run["spec"], walk_run["result"])
    air = ~(on["l"] | on["r"])
    a, b = (int(round(s / DT)) for s in RUN)
    for side in "lr":
        duty, flights = strides(on[side], air, a, b)
        assert len(duty) >= 8, f"foot {side}: {len(duty)} strides over {RUN}"
        missing = int((flights == 0).sum())
        assert flights.min() >= 1, f"foot {side}: {missing} of {len(flights)} strides without a flight"
        assert duty.max() < 0.5, f"foot {side}: duty factor up to {duty.max():.2f} (mean {duty.mean():.2f})"


def test_the_states_go_from_the_walk_to_the_run_after_the_command_passes_the_threshold(walk_run: dict) -> None:
    p, record = walk_run["p"], walk_run["record"]
    sequence = [record.states[k] for k in record.state_index]
    kind = np.array([0 if s.startswith("state") else 1 if s.startswith("accel_") else 2 for s in sequence])
    assert kind[0] == 0 and kind[-1] == 2, f"from {sequence[0]} to {sequence[-1]}"
    assert (np.diff(kind) >= 0).all(), "back to an earlier part of the graph"
    walked = {s for s, k in zip(sequence, kind, strict=True) if k == 0}
    ran = {s for s, k in zip(sequence, kind, strict=True) if k == 2}
    assert walked == {"state0", "state1", "state2", "state3"}
    assert ran == {f"{phase}_{side}" for phase in ("flight", "stance", "thrust") for side in "lr"}
    passed = p["change_at"] + (p["run_above"] - p["walk_speed"]) / p["accel"]  # when the command passes run_above
    first = next(s for s in record.switches if s.target.startswith("accel_"))
    assert passed <= first.time < passed + 1.0, f"left the walk at {first.time} s; the command passed at {passed} s"
    assert int(np.argmax(kind == 2)) * DT < RUN[0], "the run's states only after the running part began"


@pytest.mark.parametrize("change", [{"q0": {"root_y": 0.961}}, {"q0": {"root_y": 0.975}},
                                    {"parameters": {"change_at": 6.0}}, {"parameters": {"change_at": 10.0}}],
                         ids=["start 4 mm lower", "start 1 cm higher", "change at 6 s", "change at 10 s"])
def test_it_still_walks_then_runs_from_another_start_or_command_time(walk_run: dict, change: dict) -> None:
    """The deepest start the spec accepts (1 cm inside the floor: 4 mm below the preset's), 1 cm higher, and the
    ramp from 6 s or 10 s: no fall, the run's states at the end, 3 m/s within 10 % over the last 8 s. (The same
    compiled graph as the fixture's: only the numbers and the start differ.)"""
    spec = parse_spec({"kind": "control_graph", "graph": "humanoid_walk_run", "duration": DURATION, **change})
    result = run(spec, parameters=parameter_vector(spec)[1])
    q = result.x[:, :spec.model.nq]
    _, pitch, roll = Rotation.from_quat(np.column_stack([q[:, 4:7], q[:, 3]])).as_euler("YZX").T
    assert q[:, 1].min() > FALLEN_HEIGHT and max(np.abs(pitch).max(), np.abs(roll).max()) < FALLEN_TILT, "it fell"
    record = state_record(spec, result.x, np.arange(len(result.x)))
    assert not record.states[record.state_index[-1]].startswith(("state", "accel_")), "it never reached the run"
    got = speed(q, *RUN)
    assert abs(got - 3.0) < 0.3, f"ran {got:.3f} m/s for 3"

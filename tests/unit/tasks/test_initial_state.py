"""q0 and v0 are checked the same way in every task that starts a figure from a state."""

import pydantic
import pytest

from physanim import tasks

SPECS = {
    "simulate": {"kind": "simulate", "model": "double_pendulum"},
    "hybrid": {"kind": "hybrid", "model": "double_pendulum", "times": [0.0, 1.0], "motion": {}},
    "control_graph": {"kind": "control_graph", "model": "double_pendulum",
                      "graph": {"initial": "idle", "states": [{"name": "idle", "laws": [], "transitions": []}]}},
}


def error(spec: dict) -> dict:
    with pytest.raises(pydantic.ValidationError) as caught:
        tasks.parse_spec(spec)
    (only,) = caught.value.errors()
    return only


@pytest.mark.parametrize("kind", SPECS)
def test_an_unknown_coordinate_is_named(kind: str) -> None:
    e = error({**SPECS[kind], "q0": {"shoulder": 0.1, "elbow_typo": 0.2}})
    assert e["loc"][-1] == "q0" and "'elbow_typo' is not a coordinate" in e["msg"]


@pytest.mark.parametrize("kind", SPECS)
def test_a_velocity_array_needs_one_value_per_velocity(kind: str) -> None:
    e = error({**SPECS[kind], "v0": [0.0, 0.0, 0.0]})
    assert e["loc"][-1] == "v0" and "give 2 values" in e["msg"] and "got 3" in e["msg"]


@pytest.mark.parametrize("kind", SPECS)
def test_a_zero_quaternion_is_no_configuration(kind: str) -> None:
    e = error({**SPECS[kind], "model": "humanoid", "q0": [0.0] * 33})
    assert e["loc"][-1] == "q0"


@pytest.mark.parametrize("kind", SPECS)
def test_a_known_state_is_taken(kind: str) -> None:
    spec = tasks.parse_spec({**SPECS[kind], "q0": {"shoulder": 0.1}, "v0": [0.5, -0.5]})
    assert spec.q0 == {"shoulder": 0.1} and list(spec.v0) == [0.5, -0.5]

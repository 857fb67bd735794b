"""Tuning a control graph's numbers with the `tune` task: the shared objective terms are what they say on
known arrays;
CMA-ES finds a foot-placement gain that makes the hopper hold a commanded speed it could not hold,
and the tuned graph, run again as a control_graph job, moves at that speed (measured from its own
coordinates); one process or two give the same answer; a bad request names what is wrong."""

from __future__ import annotations

import numpy as np
import pydantic
import pytest

from physanim import tasks
from physanim.control.objectives import Layout, ObjectiveTerm, evaluate_terms, term_values

DT = 0.01


def test_each_term_on_a_known_rollout() -> None:
    """1 s of a figure whose coordinate x moves at 2 m/s while y dips below 0.5 in the second half; its centre
    of mass rises from 1 m at 1 m/s along the heading pi/2 (so along +y); one tracked error of 0.1."""
    t = np.arange(1, 101) * DT  # states after each step
    Z = np.column_stack([2.0 * t, np.where(t <= 0.5, 0.6, 0.4)])
    ts = np.arange(100) * DT  # outputs at each step's start
    Y = np.column_stack([np.full((100, 2), 3.0), np.zeros(100), ts + 1.0, np.full(100, 0.3),
                         np.full(100, np.pi / 2), np.full(100, 0.1)])
    layout = Layout(dt=DT, y={"torque": (0, 2), "com": (2, 5), "heading": (5, 6), "error:arm": (6, 7)},
                    coordinates={"x": 0, "y": 1})

    def value(**term: object) -> float:
        return term_values([ObjectiveTerm(**term)], layout, Y, Z)[f"0:{term['type']}"]
    assert value(type="speed", coordinate="x", value=1.5) == pytest.approx(0.25)
    assert value(type="distance", coordinate="x", after=0.5) == pytest.approx(-2.0 * 0.49)
    assert value(type="speed", value=0.5) == pytest.approx(0.25)  # the centre of mass, along its heading
    assert value(type="distance") == pytest.approx(-0.99)
    assert value(type="effort") == pytest.approx(18.0)
    assert value(type="upright", coordinate="y", value=0.5) == pytest.approx(0.01)
    below = np.mean(np.where(t <= 0.5, 0.0, 0.1 ** 2))  # 0.1 m short of 0.5 in the second half only
    assert value(type="height", coordinate="y", value=0.5) == pytest.approx(below)
    short = np.mean((ts + 1.0 - 1.5).clip(max=0.0) ** 2)  # the centre of mass is below 1.5 m for 0.5 s
    assert value(type="height", value=1.5) == pytest.approx(short)
    assert value(type="heading", value=1.0) == pytest.approx((np.pi / 2 - 1.0) ** 2)
    assert value(type="turn_rate", value=0.1) == pytest.approx(0.01)
    assert value(type="tracking") == pytest.approx(0.01) == value(type="tracking", object="arm")
    assert value(type="reach", target=(0.0, 2.0, 0.3)) == pytest.approx(0.01 ** 2)
    terms = [ObjectiveTerm(type="effort", weight=0.5), ObjectiveTerm(type="speed", coordinate="x", weight=2.0)]
    assert evaluate_terms(terms, layout, Y, Z) == pytest.approx(0.5 * 18.0 + 2.0 * 4.0)
    assert evaluate_terms(terms, layout, Y * np.nan, Z) == 1e30  # a diverged rollout


def test_a_search_over_one_number_converges() -> None:
    """pycma cannot search one dimension on its own (its bounds fail there); cma_tune pads it."""
    from physanim.control.tuning import cma_tune

    for x0 in (0.0, 0.15):  # from a bound, and from inside
        result = cma_tune(lambda xs: [float((x[0] - 0.1) ** 2) for x in xs], x0=np.array([x0]),
                          lower=np.array([0.0]), upper=np.array([0.3]), population=5, generations=30)
        assert result.x.shape == (1,) and result.x[0] == pytest.approx(0.1, abs=1e-3)


def hopper_tuning(processes: int, seed: int = 3) -> dict:
    return {"kind": "tune", "processes": processes, "cma": {"generations": 5, "population": 6, "seed": seed},
            "graph": {"spec": {"graph": "raibert_hopper", "q0": {"base_y": 0.8}, "duration": 6.0,
                               "parameters": {"speed": 1.0, "placement_gain": 0.0}},
                      "parameters": [{"name": "placement_gain", "lower": 0.0, "upper": 0.3}],
                      "objective": [{"type": "speed", "coordinate": "base_x", "value": 1.0, "after": 2.0}]}}


def mean_speed(motion, after: float) -> float:  # noqa: ANN001
    t, x = np.asarray(motion.times), np.asarray(motion.coordinates["base_x"])
    k = int(np.searchsorted(t, after))
    return float((x[-1] - x[k]) / (t[-1] - t[k]))


def test_the_tuned_hopper_holds_the_speed_it_could_not() -> None:
    motion = tasks.solve(tasks.parse_spec(hopper_tuning(processes=1))).motion
    assert motion.kind == "tune" and motion.solver.name == "cma-es" and motion.solver.status == "succeeded"
    assert motion.validity["initial_objective"] > 0.5  # no placement feedback: it never gets going
    assert motion.solver.objective < 1e-2 * motion.validity["initial_objective"]
    assert 0.0 < motion.solver_state["tuned"]["placement_gain"] < 0.3
    assert mean_speed(motion, 2.0) == pytest.approx(1.0, rel=0.05)
    # the tuned graph is a control_graph spec: run on its own, it moves the same
    again = tasks.solve(tasks.parse_spec(motion.solver_state["control_graph"])).motion
    assert again.kind == "control_graph"
    assert mean_speed(again, 2.0) == pytest.approx(mean_speed(motion, 2.0), abs=1e-9)
    assert motion.graph is not None and motion.graph.switches  # it is the graph's motion, states and all


def test_one_process_or_two_give_the_same_search() -> None:
    one = tasks.solve(tasks.parse_spec(hopper_tuning(processes=1, seed=5))).motion
    two = tasks.solve(tasks.parse_spec(hopper_tuning(processes=2, seed=5))).motion
    assert one.solver_state["tuned"] == two.solver_state["tuned"]
    assert one.solver_state["search"]["history"] == two.solver_state["search"]["history"]


def refused(change: dict) -> str:
    spec = hopper_tuning(processes=1)
    spec["graph"] = {**spec["graph"], **change}
    with pytest.raises(pydantic.ValidationError) as caught:
        tasks.parse_spec(spec)
    (error,) = caught.value.errors()
    return ".".join(map(str, error["loc"])) + ": " + error["msg"]


def test_bad_requests_name_what_is_wrong() -> None:
    assert "graph.parameters: Value error, item 0: 'placement_gian' is not a number of this control graph" in refused(
        {"parameters": [{"name": "placement_gian", "lower": 0.0, "upper": 0.3}]})
    assert "'base_z' is not a coordinate" in refused(
        {"objective": [{"type": "speed", "coordinate": "base_z", "value": 1.0}]})
    assert "graph.spec: Value error, graph: there is no graph preset named 'no_such_preset'" in refused(
        {"spec": {"graph": "no_such_preset"}})
    assert "lower (0.3) must be below upper (0.1)" in refused(
        {"parameters": [{"name": "thrust", "lower": 0.3, "upper": 0.1}]})
    assert "this control graph tracks nothing" in refused({"objective": [{"type": "tracking"}]})
    assert "an upright term needs a coordinate" in refused({"objective": [{"type": "upright"}]})

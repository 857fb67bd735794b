"""Tuning any task's controller by naming its numbers (`tune` with `task`): a tracking scene's gains, a
planar biped's walking numbers and a sensor-actuator network's delays and thresholds, each measured by
running the tuned spec again as a job of its own kind;
the shared objective vocabulary refuses what a task cannot measure, and an unknown number is named."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pydantic
import pytest

from physanim import tasks

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def example(name: str) -> dict:
    return json.loads((EXAMPLES / f"{name}.json").read_text())


def rms_error(spec: dict) -> float:
    return tasks.solve(tasks.parse_spec(spec)).motion.validity["arm.rms_error_rad"]


def test_tuning_a_tracking_controllers_gains_lowers_its_tracking_error() -> None:
    spec = example("tune_tracking_gains")
    spec["cma"] = {"generations": 6, "population": 8, "seed": 2}
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.kind == "tune" and motion.solver.status == "succeeded"
    untuned = rms_error(spec["task"]["spec"])
    tuned_spec = motion.solver_state["tracking"]
    gains = tuned_spec["objects"][0]["gains"]
    assert gains == {"kp": motion.solver_state["tuned"]["arm.kp"], "kd": motion.solver_state["tuned"]["arm.kd"]}
    tuned = rms_error(tuned_spec)  # the tuned spec, run again as a tracking job
    assert untuned > 0.3 and tuned < 0.1 * untuned
    assert motion.validity["arm.rms_error_rad"] == pytest.approx(tuned, rel=1e-9)  # the motion is the tuned run
    assert motion.solver.objective < motion.validity["initial_objective"]


def walking_speed(spec: dict, start: float = 2.0) -> float:
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    t, x, y = (np.asarray(v) for v in (motion.times, motion.coordinates["base_x"], motion.coordinates["base_y"]))
    assert y.min() > 0.85  # it walked: the hips never sank toward the floor
    k = int(np.searchsorted(t, start))
    return float((x[-1] - x[k]) / (t[-1] - t[k]))


def test_tuning_a_bipeds_walking_numbers_raises_its_speed_to_the_command() -> None:
    """examples/tune_biped_gains.json as it is: SIMBICON's balance gains, torso lean and step time for a
    commanded 0.9 m/s the preset misses (it walks about 0.45 m/s)."""
    spec = example("tune_biped_gains")
    command = spec["task"]["objective"][0]["value"]
    untuned = walking_speed(spec["task"]["spec"])
    assert abs(untuned - command) > 0.4
    motion = tasks.solve(tasks.parse_spec({**spec, "processes": 2})).motion
    tuned_spec = motion.solver_state["control_graph"]
    assert set(tuned_spec["parameters"]) == {p["name"] for p in spec["task"]["parameters"]}
    assert walking_speed(tuned_spec) == pytest.approx(command, rel=0.05)
    # and it keeps walking at that speed well past the 6 s it was tuned over
    assert walking_speed({**tuned_spec, "duration": 20.0}, start=6.0) == pytest.approx(command, rel=0.1)


def network_speed(spec: dict, start: float = 2.0) -> tuple[float, dict]:
    """The mean speed of a san spec's creature from `start` on, and the trial's Motion (as JSON)."""
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    t, x = np.asarray(motion.times), np.asarray(motion.coordinates["base_x"])
    k = int(np.searchsorted(t, start))
    return float((x[-1] - x[k]) / (t[-1] - t[k])), motion.model_dump(mode="json")


def test_tuning_a_networks_delays_and_thresholds_brings_its_walk_to_the_commanded_speed() -> None:
    """examples/tune_san_quadruped.json as it is: the quadruped's found network (examples/san_run.json) walks
    about 0.8 m/s; its actuator nodes' delays and thresholds are tuned for 0.5 m/s."""
    spec = example("tune_san_quadruped")
    command = spec["task"]["objective"][0]["value"]
    untuned, _ = network_speed(spec["task"]["spec"])
    assert abs(untuned - command) > 0.25
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.kind == "tune" and motion.solver.status == "succeeded" and motion.network is not None
    tuned_spec, tuned = motion.solver_state["san"], motion.solver_state["tuned"]
    assert set(tuned) == {p["name"] for p in spec["task"]["parameters"]}
    speed, rerun = network_speed(tuned_spec)  # the tuned spec, run again as a san job
    assert speed == pytest.approx(command, rel=0.05) and rerun["validity"]["fell"] == 0.0
    assert rerun["coordinates"] == motion.model_dump(mode="json")["coordinates"]  # the motion is the tuned trial
    assert "the tuned network travelled" in motion.solver.return_status
    # only the named numbers moved: every weight, the hidden nodes' delays and thresholds are the found network's
    found, network = spec["task"]["spec"]["network"], tuned_spec["network"]
    assert network["weights"] == found["weights"] and network["nodes"] == found["nodes"]
    assert network["delays"][:4] == found["delays"][:4] and network["thresholds"][:4] == found["thresholds"][:4]
    assert network["delays"][4:] == [tuned[f"delay.{n}"] for n in ("hip_f", "knee_f", "hip_b", "knee_b")]
    assert motion.solver.objective < 0.1 * motion.validity["initial_objective"]


def refused(spec: dict) -> str:
    with pytest.raises(pydantic.ValidationError) as caught:
        tasks.parse_spec(spec)
    (error,) = caught.value.errors()
    return ".".join(map(str, error["loc"])) + ": " + error["msg"]


def test_what_cannot_be_tuned_or_measured_is_named() -> None:
    spec = example("tune_tracking_gains")
    task = spec["task"]

    def variant(**change: object) -> dict:
        return {**spec, "task": {**task, **change}}
    assert "tune.task.parameters: Value error, item 0: 'arm.kq' is not a number of this tracking scene; known: " \
           "arm.kp, arm.kd" in refused(variant(parameters=[{"name": "arm.kq", "lower": 1, "upper": 2}]))
    assert "no tracked object 'leg'; tracked: arm" in refused(variant(objective=[{"type": "tracking",
                                                                                 "object": "leg"}]))
    assert "this tracking scene does not record the centre of mass; give a coordinate" in refused(
        variant(objective=[{"type": "speed", "value": 1.0}]))
    assert "'arm.wrist' is not a coordinate of this tracking scene" in refused(
        variant(objective=[{"type": "upright", "coordinate": "arm.wrist"}]))
    assert "a 'simulate' task has no numbers to tune" in refused(variant(spec={"kind": "simulate"}))
    replay = {"kind": "tracking", "objects": [{"type": "figure", "name": "lamp", "model": "luxo", "controller": "lqr",
                                               "reference": {"times": [0, 1], "coordinates": {"base_x": [0, 0]}}}]}
    assert "objects.0.controller: an 'lqr' replay's gains are designed" in refused(variant(spec=replay))
    assert "shooting cannot differentiate a height term" in refused(
        {"kind": "tune", "method": "shooting", "objective": [{"type": "height", "value": 0.1}]})
    san = example("tune_san_quadruped")

    def san_variant(**change: object) -> dict:
        return {**san, "task": {**san["task"], **change}}
    assert "item 0: delay.hip_f lies in [0.05, 1]; bounds [0, 1] reach outside it" in refused(
        san_variant(parameters=[{"name": "delay.hip_f", "lower": 0.0, "upper": 1.0}]))
    assert "'weight.hip_f.tail' is not a number of this network; known: weight.h1.foot_f" in refused(
        san_variant(parameters=[{"name": "weight.hip_f.tail", "lower": -1, "upper": 1}]))
    searching = {"kind": "san", "creature": "quadruped", "search": {"seed": 1}}
    assert "network: a tune takes the network to tune" in refused(san_variant(spec=searching))
    graph = example("tune_biped_gains")
    assert "tracks nothing" in refused({**graph, "task": {**graph["task"], "objective": [{"type": "tracking"}]}})

"""The general `spacetime` task: its spec names bad fields, its examples solve (the particle's as the
seed's problem does), point constraints get handles, a given guess is where the solver starts."""

import json
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.spacetime import particle

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
SWING = {"kind": "spacetime", "model": "pendulum", "phases": [{"name": "swing", "steps": 20, "duration": 1.5}],
         "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                         {"type": "pose", "at": "end", "q": {"hinge": 2.0}, "v": {"hinge": 0.0}}]}


def messages(data: dict) -> str:
    with pytest.raises(ValidationError) as err:
        tasks.parse_spec(data)
    return str(err.value)


def test_bad_specs_name_what_is_wrong() -> None:
    bad_coordinate = {**SWING, "constraints": [{"type": "pose", "at": "start", "q": {"elbow": 1.0}}]}
    assert "constraints[0] (pose): no coordinate named ['elbow']" in messages(bad_coordinate)
    bad_event = {**SWING, "constraints": [{"type": "pose", "at": "takeoff.start", "q": {"hinge": 1.0}}]}
    assert "is not an event" in messages(bad_event)
    assert "no built-in model named 'lamp'" in messages({**SWING, "model": "lamp"})
    assert "give a duration, or min_duration and max_duration" in messages(
        {**SWING, "phases": [{"name": "swing", "steps": 20}]})
    assert "seed-sqp handles equality constraints only" in messages(
        {**SWING, "solver": "seed-sqp", "constraints": [*SWING["constraints"], {"type": "torque_limits"}]})
    too_many = {**SWING, "phases": [{"name": "s", "steps": 10**6, "duration": 1.0}]}
    assert "less than or equal to 2000" in messages(too_many)


@pytest.mark.parametrize("name", ["spacetime_particle.json", "spacetime_acrobot.json", "jump_default.json",
                                  "jump_obstacle.json", "jump_two_hops.json"])
def test_examples_validate(name: str) -> None:
    spec = tasks.parse_spec(json.loads((EXAMPLES / name).read_text()))
    assert spec.kind in ("spacetime", "jump")


def test_the_particle_example_is_the_particle_task() -> None:
    data = json.loads((EXAMPLES / "spacetime_particle.json").read_text())
    motion = tasks.solve(tasks.parse_spec(data)).motion
    expected = particle.solve(particle.ParticleProblem(mass=1.0, start=0.0, end=2.0, duration=1.5, steps=200,
                                                       solver="seed-sqp"))
    assert motion.solver.status == "succeeded" and motion.solver.name == "seed-sqp"
    np.testing.assert_allclose(motion.coordinates["x"], expected.x, atol=1e-9)
    np.testing.assert_allclose(motion.forces["f"], expected.f, atol=1e-7)


def test_a_point_constraint_gets_a_handle_and_is_met() -> None:
    data = {**SWING, "constraints": [SWING["constraints"][0],
                                     {"type": "point", "name": "bob", "body": "bob", "at": "end",
                                      "position": {"x": 0.6}, "velocity": {"x": 0.0, "y": 0.0}}]}
    motion = tasks.solve(tasks.parse_spec(data)).motion
    assert motion.solver.status == "succeeded"
    assert motion.bodies["bob"].position[-1][0] == pytest.approx(0.6, abs=1e-8)
    (handle,) = motion.handles
    assert handle.bind == {"x": "constraints.1.position.x"} and handle.position[0] == 0.6


def test_a_given_guess_is_where_the_solver_starts() -> None:
    guess = {"times": [0.0, 0.75, 1.5], "q": {"hinge": [0.0, -1.0, 2.0]}}

    def middle(data: dict) -> float:
        motion = tasks.solve(tasks.parse_spec(data)).motion
        return motion.coordinates["hinge"][len(motion.times) // 2]

    after_one = {**SWING, "max_iterations": 1}
    assert abs(middle({**after_one, "guess": guess}) - middle(after_one)) > 0.3  # started elsewhere
    assert middle({**SWING, "guess": guess}) == pytest.approx(middle(SWING), abs=1e-6)  # same optimum
    with pytest.raises(ValidationError, match="has 2 values for 3 times"):
        tasks.parse_spec({**SWING, "guess": {"times": [0.0, 0.75, 1.5], "q": {"hinge": [0.0, 1.0]}}})


def test_a_missed_pose_is_a_ghost_of_the_figure_in_the_pose_asked() -> None:
    """From rest at 0 to 2 m at rest through -1 m at rest half-way, with at most 2 N: the poses at 0.5 s and at
    the end are missed (IPOPT reports the problem infeasible); each is a still ghost in its pose."""
    model = {"name": "particle", "planar": True, "actuators": [{"name": "f", "joint": "x"}],
             "bodies": [{"name": "particle", "joint": {"name": "x", "type": "prismatic", "axis": [1, 0, 0]},
                         "mass": 1.0}]}
    spec = {"kind": "spacetime", "model": model, "phases": [{"name": "move", "steps": 30, "duration": 1.0}],
            "constraints": [{"type": "pose", "name": "A", "at": "start", "q": {"x": 0.0}, "v": {"x": 0.0}},
                            {"type": "pose", "name": "B", "at": "end", "q": {"x": 2.0}, "v": {"x": 0.0}},
                            {"type": "torque_limits", "name": "weak", "limits": {"f": [-2.0, 2.0]}},
                            {"type": "pose", "name": "C", "at": 0.5, "q": {"x": -1.0}, "v": {"x": 0.0}}],
            "objectives": [{"type": "torque_squared"}], "transcription": "finite_differences"}
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.solver.status == "infeasible"
    ghosts = {g.name: g for g in motion.ghosts}
    assert set(ghosts) == {"missed_B", "missed_C"}  # A was met: no ghost
    for name, x, at in (("missed_B", 2.0, "1.000"), ("missed_C", -1.0, "0.500")):
        g = ghosts[name]
        assert g.coordinates["x"] == [x] * len(motion.times) and f"t = {at} s" in g.label
        assert g.bodies["particle"].position[0][0] == pytest.approx(x)
    reached = motion.coordinates["x"][len(motion.times) // 2]
    assert abs(reached - -1.0) > 0.5  # the motion itself is far from the pose the ghost shows

"""Transitions between given motions: seams continuous, physical, less torque than the baselines,
too short a transition reported infeasible by name, clips checked against the model."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.spacetime import transition as tr

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def example(name: str, **changes: object) -> tasks.TaskSpec:
    return tasks.parse_spec({**json.loads((EXAMPLES / name).read_text()), **changes})


@pytest.fixture(scope="module", params=["transition_hops.json", "transition_walk_squat.json"])
def solved(request: pytest.FixtureRequest) -> tuple:
    spec = example(request.param)
    return spec, tasks.solve(spec).motion


def test_the_seams_are_continuous(solved: tuple) -> None:
    """The transition starts at clip A's q and v where it leaves A and ends at B's (moved along the
    floor) where it enters B: solved again here through the domain functions, and read off the Motion."""
    spec, motion = solved
    model = spec.the_model()
    names = model.coordinate_names()
    a, b = spec.first.clip(names), spec.second.clip(names)
    solution, seams, _ = tr.solve_transition(model, a, spec.first.leave, b, spec.second.enter, steps=spec.steps,
                                             duration=spec.duration, max_iterations=spec.max_iterations)
    assert solution.result.status == "succeeded"
    qa, va, _ = a.state(spec.first.leave)
    qb, vb, _ = b.state(spec.second.enter)
    shift = tr.clip_shift(model, seams, solution.q[-1])
    np.testing.assert_allclose(solution.q[0], qa, atol=1e-6)
    np.testing.assert_allclose(solution.v[0], va, atol=1e-4)
    np.testing.assert_allclose(solution.q[-1], qb + shift, atol=1e-6)
    np.testing.assert_allclose(solution.v[-1], vb, atol=1e-4)
    assert np.abs(shift[[2, *range(3, len(names))]]).max() == 0.0  # only the root's x and y move clip B
    times = np.asarray(motion.times)
    q = np.stack([motion.coordinates[n] for n in names], axis=1)
    seam_a, seam_b = (np.argmin(np.abs(times - s.time)) for s in motion.seams)
    np.testing.assert_allclose(q[seam_a], qa, atol=1e-6)
    np.testing.assert_allclose(q[seam_b], qb + shift, atol=1e-6)
    assert np.all(np.diff(times) > 0)


def test_the_transition_is_physical_and_needs_less_torque_than_the_baselines(solved: tuple) -> None:
    """The transition's contact forces explain its root, it stays within the joint limits and has no
    impulse at its seams, and it needs less torque than the Hermite interpolation (30 % less than the
    cross-fade for the hops). The walk's baselines stand on feet that are in the air (a baseline's foot
    pushes only where it touches the floor): their torques are low because a phantom force holds them
    up, which is why the cross-fade is not beaten there in torque alone."""
    spec, motion = solved
    v = motion.validity
    assert motion.solver.status == "succeeded"
    assert v["transition_unexplained_base_force_rms_N"] < 1e-3  # its contact forces explain its root motion
    assert v["transition_unexplained_base_moment_rms_Nm"] < 1e-3
    assert v["transition_joint_limit_excess"] < 1e-6  # no foot whirling past its ankle's range
    assert v["transition_torque_rms_Nm"] < v["hermite_torque_rms_Nm"]
    assert v["transition_seam_velocity_jump"] < 1e-4 and v["hermite_seam_velocity_jump"] < 1e-9
    assert v["crossfade_seam_velocity_jump"] > 0.01  # the cross-fade jumps in velocity at its seams (an impulse)
    if spec.model == "luxo":
        assert v["transition_torque_rms_Nm"] <= 0.7 * v["crossfade_torque_rms_Nm"]
        assert v["crossfade_unexplained_base_moment_rms_Nm"] > 0.1  # the cross-fade's contacts cannot explain it
    else:
        assert v["crossfade_unexplained_base_force_rms_N"] > 100.0  # held up by a phantom: its stance foot
        assert v["hermite_unexplained_base_force_rms_N"] > 10.0  # lifts 6 cm, the Hermite's 1.5 cm
    assert {g.name for g in motion.ghosts} == {"crossfade", "hermite"}
    for ghost in motion.ghosts:
        assert all(len(series) == len(motion.times) for series in ghost.coordinates.values())
        assert set(ghost.bodies) == set(motion.bodies)


def test_a_standing_foot_is_held_on_all_its_points_with_the_grounds_give(solved: tuple) -> None:
    """The walk stands on a foot the soft ground left tilted (heel and toe mm apart in height): both
    points hold it, each within the give of where it was held and still horizontally, so that the foot
    rolls flat with both pushing (held on its heel alone it was a pivot the figure balanced on by
    whirling its other foot)."""
    spec, motion = solved
    model = spec.the_model()
    names = model.coordinate_names()
    seams = tr.seams(model, spec.first.clip(names), spec.first.leave, spec.second.clip(names), spec.second.enter)
    if spec.model == "luxo":
        assert seams.give == 0.0  # a spacetime clip stands level
        return
    assert sorted(seams.leaving) == ["heel_r", "toe_r"] and len(seams.entering) == 4
    assert 1e-3 < seams.give < 5e-3
    figure = tr.Figure.of(model)
    times = np.asarray(motion.times)
    inside = (times >= motion.seams[0].time + 0.05) & (times <= motion.seams[1].time)  # after it settles
    q = np.stack([motion.coordinates[n] for n in names], axis=1)[inside]
    position = np.stack([np.asarray(figure.contact_function()(x, np.zeros(figure.nv))[0]) for x in q])
    for point in seams.leaving:  # held at the nodes; between them the spline may drift a tenth of a millimetre
        k = figure.contacts.index(point)
        assert np.ptp(position[:, 0, k]) < 5e-4
        assert np.ptp(position[:, 1, k]) <= 2 * seams.give + 5e-4


def test_a_transition_shorter_than_physics_allows_is_infeasible_by_name(tmp_path: Path) -> None:
    """Run as a job runs, in a process of its own: IPOPT's linear solver keeps what it learnt (its pivot
    tolerance) from one solve to the next in a process, so an infeasible problem met after others may
    end at the iteration limit instead of being detected."""
    spec = {**json.loads((EXAMPLES / "transition_hops.json").read_text()), "duration": 0.05}
    (tmp_path / "short.json").write_text(json.dumps(spec))
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "solve", str(tmp_path / "short.json"), "-o",
                           str(tmp_path / "motion.json")], capture_output=True, text=True, timeout=300)
    motion = json.loads((tmp_path / "motion.json").read_text())
    assert motion["solver"]["status"] == "infeasible", done.stderr
    names = {v["name"].split()[0] for v in motion["violated_constraints"]}
    assert names & {"dynamics", "contact_acceleration", "contact_position", "torque_limits"}, names
    assert "infeasible" in done.stderr and "worst: dynamics" in done.stderr


def test_bad_clips_are_refused_by_field() -> None:
    spec = json.loads((EXAMPLES / "transition_hops.json").read_text())
    lacking = {**spec, "first": {**spec["first"], "coordinates": {k: v for k, v in spec["first"]["coordinates"].items()
                                                                   if k != "knee"}}}
    for bad, loc, words in ((lacking, ("first", "coordinates"), "the clip lacks knee"),
                            ({**spec, "first": {**spec["first"], "leave": 5.0}}, ("first", "leave"),
                             "5.0 s is outside the clip"),
                            ({**spec, "second": {**spec["second"], "enter": 9.0}}, ("second", "enter"),
                             "9.0 s is outside the clip")):
        with pytest.raises(ValidationError) as caught:
            tasks.parse_spec(bad)
        (error,) = caught.value.errors()
        assert error["loc"][-len(loc):] == loc and words in error["msg"]
    with pytest.raises(ValidationError, match="give a job id, or times and coordinates"):
        tasks.parse_spec({**spec, "first": {"leave": 0.5}})

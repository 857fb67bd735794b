"""The control-point (B-spline) transcription: exact where the answer is in its space, a window
re-solve that leaves the rest of the motion alone, refinement that adds control points only where
the equations of motion are missed between nodes."""

import numpy as np
import pytest

from physanim import tasks
from physanim.spacetime import solve as engine
from physanim.spacetime.constraints import PoseConstraint
from physanim.spacetime.luxo import LuxoJump, initial_guess, problem_of
from physanim.spacetime.refine import carried_over, finer_layout, midpoint_residuals, solve_refined
from physanim.spacetime.transcription import Knots, SplineLayout
from physanim.tasks.spacetime import SpacetimeSpec

from .helpers import particle_problem

CASE = {"mass": 3.0, "start": 0.5, "end": 2.5, "duration": 2.0, "gravity": -9.81}


def test_the_particle_is_the_analytic_cubic() -> None:
    """Rest to rest, min int f^2: x is a cubic, f linear; the spline space holds the cubic and the
    objective integrates a linear f exactly, so nodes, torques and cost are the continuous answer."""
    m, a, b, T, g = CASE["mass"], CASE["start"], CASE["end"], CASE["duration"], CASE["gravity"]
    solution = engine.solve(particle_problem(**CASE, steps=21, rest=True), transcription="bspline")
    assert solution.result.status == "succeeded"
    t = solution.t
    np.testing.assert_allclose(solution.q[:, 0], a + (b - a) * (3 * (t / T) ** 2 - 2 * (t / T) ** 3), atol=1e-10)
    np.testing.assert_allclose(solution.u[:, 0], 6 * m * (b - a) / T**2 * (1 - 2 * t / T) - m * g, atol=1e-8)
    assert solution.result.objective == pytest.approx(12 * m**2 * (b - a) ** 2 / T**3 + m**2 * g**2 * T, rel=1e-9)
    assert solution.result.x.size == 23 + 21  # 20 intervals: 23 control points and 21 torques, no q, v, a per node


def test_fewer_control_points_still_hold_the_cubic() -> None:
    """Four control points (one span, no interior knot) are a cubic already."""
    problem = particle_problem(**CASE, steps=21, rest=True)
    solution = engine.solve(problem, transcription="bspline", layout=SplineLayout.uniform([4]))
    T, a, b = CASE["duration"], CASE["start"], CASE["end"]
    np.testing.assert_allclose(solution.q[:, 0], a + (b - a) * (3 * (solution.t / T) ** 2 - 2 * (solution.t / T) ** 3),
                               atol=1e-10)


def test_knot_insertion_keeps_the_curve() -> None:
    coarse = Knots.uniform(6)
    finer = coarse.insert([0.1, 0.55])
    c = np.random.default_rng(0).normal(size=(coarse.size, 2))
    s = np.linspace(0, 1, 201)
    np.testing.assert_allclose(finer.basis(s) @ (coarse.refinement(finer) @ c), coarse.basis(s) @ c, atol=1e-12)


def _pendulum(transcription: str, middle: float = 1.0, **extra: object) -> SpacetimeSpec:
    return SpacetimeSpec.model_validate({
        "kind": "spacetime", "model": "pendulum", "transcription": transcription,
        "phases": [{"name": "swing", "steps": 40, "duration": 2.0}],
        "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                        {"type": "pose", "name": "middle", "at": 1.0, "q": {"hinge": middle}},
                        {"type": "pose", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0.0}}],
        **extra})


@pytest.mark.parametrize("transcription", ["hermite_simpson", "bspline"])
def test_a_window_re_solve_changes_only_the_window(transcription: str) -> None:
    first = engine.solve(_pendulum(transcription).problem(), transcription=transcription)
    edited = _pendulum(transcription, middle=1.5).problem()  # the middle constraint, inside [0.5, 1.5] s
    again = engine.solve(edited, transcription=transcription, warm_start=first.warm_start(), window=(0.5, 1.5))
    assert again.result.status == "succeeded"
    assert again.q[np.argmin(np.abs(again.t - 1.0)), 0] == pytest.approx(1.5, abs=1e-8)  # the edit is met
    outside = (first.t < 0.5) | (first.t > 1.5)
    np.testing.assert_allclose(again.q[outside], first.q[outside], atol=1e-9)
    np.testing.assert_allclose(again.v[outside], first.v[outside], atol=1e-9)
    inside = ~outside
    assert np.max(np.abs(again.q[inside] - first.q[inside])) > 0.1  # the window did move
    for edge in (0.5, 1.5):  # continuous at the window's ends: the samples on each side meet smoothly
        k = int(np.argmin(np.abs(again.t - edge)))
        np.testing.assert_allclose(again.q[k], first.q[k], atol=1e-9)
        np.testing.assert_allclose(again.v[k], first.v[k], atol=1e-6)
    full = engine.solve(edited, transcription=transcription, warm_start=first.warm_start())
    assert full.result.objective < again.result.objective  # the full re-solve had more freedom


def test_a_window_needs_an_earlier_result_of_the_same_structure() -> None:
    with pytest.raises(engine.WindowError, match="window"):
        engine.solve(_pendulum("bspline").problem(), transcription="bspline", window=(0.5, 1.5))


def test_a_window_of_finite_differences_is_refused_by_the_spec() -> None:
    with pytest.raises(ValueError, match="windows are re-solved by ipopt with the hermite_simpson or bspline"):
        _pendulum("finite_differences", window={"t0": 0.5, "t1": 1.5}, warm_start="abc")
    with pytest.raises(ValueError, match="a window re-solves part of an earlier result"):
        _pendulum("bspline", window={"t0": 0.5, "t1": 1.5})
    with pytest.raises(ValueError, match="must come after"):
        _pendulum("bspline", window={"t0": 1.5, "t1": 0.5}, warm_start="abc")
    with pytest.raises(ValueError, match="only the bspline"):
        _pendulum("hermite_simpson", control_points=10)
    with pytest.raises(ValueError, match="phase 0 .* 4 to steps"):
        _pendulum("bspline", control_points=3)


def test_refinement_adds_control_points_only_where_the_residual_was_large() -> None:
    problem = _pendulum("bspline").problem()
    coarse = engine.solve(problem, transcription="bspline", layout=SplineLayout.on_nodes([8], [40]))
    residuals = midpoint_residuals(coarse)[0]
    tolerance = float(np.quantile(residuals, 0.7))  # about a third of the intervals are above it
    finer, split = finer_layout(coarse, [residuals], tolerance)
    assert split > 0
    steps = problem.phases[0].steps
    old_ends = np.rint(coarse.transcribed.layout.phases[0].breakpoints * steps).astype(int)
    new_knots = set(finer.phases[0].interior) - set(coarse.transcribed.layout.phases[0].interior)
    for knot in new_knots:  # each new knot splits a span that held an interval above the tolerance
        k = int(round(knot * steps))
        a, b = old_ends[old_ends < k].max(), old_ends[old_ends > k].min()
        assert np.max(residuals[a:b]) > tolerance
    quiet = [(a, b) for a, b in zip(old_ends[:-1], old_ends[1:], strict=True) if np.max(residuals[a:b]) <= tolerance]
    assert quiet  # and spans whose intervals were all below it are left alone
    for a, b in quiet:
        assert not any(a < round(k * steps) < b for k in new_knots)
    warm = carried_over(coarse, problem, finer)  # the coarse curve, exactly, on the finer space
    carried = engine.solve(problem, transcription="bspline", layout=finer, warm_start=warm, max_iterations=1)
    assert carried.warm_started


def test_each_level_is_no_worse_than_the_last() -> None:
    problem = _pendulum("bspline").problem()
    solution, levels = solve_refined(problem, control_points=[5], levels=4, tolerance=0.003)
    assert len(levels) >= 3 and all(level.status == "succeeded" for level in levels)
    variables = [level.variables for level in levels]
    assert variables == sorted(variables) and variables[-1] > variables[0]
    for before, after in zip(levels, levels[1:], strict=False):
        assert after.objective <= before.objective * (1 + 1e-6)
    assert sum(solution.transcribed.layout.sizes) == levels[-1].control_points[0]


@pytest.mark.parametrize("transcription", ["hermite_simpson", "bspline"])
def test_a_window_inside_a_stance_re_solves_the_landing_alone(transcription: str) -> None:
    """The lamp's last pose edited (neck -0.5 -> -0.2 rad) and only [0.75 s, end] of the landing re-solved:
    the rows of the fixed part are constants there, which must not stall the solver."""
    spec = LuxoJump(transcription=transcription, steps=40)
    problem = problem_of(spec)
    first = engine.solve(problem, transcription=transcription, guess=initial_guess(spec, problem))
    constraints = [c.model_copy(update={"q": {**c.q, "neck": -0.2}}) if c.name == "end" else c
                   for c in problem.constraints]
    edited = problem.model_copy(update={"constraints": constraints})
    again = engine.solve(edited, transcription=transcription, warm_start=first.warm_start(),
                         window=(0.75, float(first.t[-1]) + 1.0))
    assert again.result.status == "succeeded"
    neck = problem.model.coordinate_names().index("neck")
    assert again.q[-1, neck] == pytest.approx(-0.2, abs=1e-8)
    before = first.t < 0.75
    np.testing.assert_allclose(again.q[before], first.q[before], atol=1e-9)
    np.testing.assert_allclose(again.v[before], first.v[before], atol=1e-9)


def test_a_refined_spec_reports_every_level() -> None:
    spec = _pendulum("bspline", control_points=5, refine={"levels": 3, "tolerance": 0.003})
    messages: list[str] = []
    motion = tasks.solve(spec, report=lambda progress: messages.append(progress.message)).motion
    assert motion.solver.status == "succeeded"
    levels = sorted(k for k in motion.validity if k.endswith("_variables"))
    assert levels == ["level_1_variables", "level_2_variables", "level_3_variables"]
    counts = [motion.validity[k] for k in levels]
    assert counts == sorted(counts) and counts[0] < counts[-1]
    assert any(m.startswith("level 1 of 3") for m in messages) and any(m.startswith("level 3 of 3") for m in messages)
    assert len(motion.control_points.times) == counts[-1] - 41  # the variables: control points, 41 torques


@pytest.mark.parametrize("transcription", ["hermite_simpson", "bspline"])
def test_a_keyframe_added_starts_from_the_earlier_motion(transcription: str) -> None:
    """A constraint added (what dragging a control point does the first time) is a new structure, but its
    variables are laid out as before: the earlier solution is its first guess (not its multipliers)."""
    spec = LuxoJump(transcription=transcription, steps=40)
    problem = problem_of(spec)
    first = engine.solve(problem, transcription=transcription, guess=initial_guess(spec, problem))
    k, neck = int(np.argmin(np.abs(first.t - 0.5))), problem.model.coordinate_names().index("neck")
    keyframe = PoseConstraint(type="pose", name="keyframe", at=float(first.t[k]), q={"neck": first.q[k, neck] + 0.1})
    keyed = problem.model_copy(update={"constraints": [*problem.constraints, keyframe]})
    cold = engine.solve(keyed, transcription=transcription, guess=initial_guess(spec, keyed))
    again = engine.solve(keyed, transcription=transcription, warm_start=first.warm_start())
    assert again.started_from_earlier and not again.warm_started and not cold.started_from_earlier
    assert again.result.status == cold.result.status == "succeeded"
    assert again.q[k, neck] == pytest.approx(first.q[k, neck] + 0.1, abs=1e-6)
    assert again.result.iterations < cold.result.iterations

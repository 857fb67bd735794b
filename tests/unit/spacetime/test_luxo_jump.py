"""The Luxo jump: lands on the target, keeps its stance feet still, anticipates and follows through,
falls at g in flight, and its own torques re-simulated land where it did."""

import casadi as ca
import numpy as np
import pytest

from physanim.dynamics import Figure, contact_points_world
from physanim.spacetime.luxo import LuxoJump, com_heights, solve_jump

TARGET = 0.3


@pytest.fixture(scope="module")
def jump():
    spec = LuxoJump(target={"x": TARGET})
    solution, motion = solve_jump(spec)
    assert solution.result.status == "succeeded", solution.result.return_status
    return spec, solution, motion


def phase_samples(solution, name: str) -> np.ndarray:
    names = [p.name for p in solution.problem.phases]
    return np.flatnonzero(solution.phase == names.index(name))


def test_lands_on_the_target(jump) -> None:
    _, solution, motion = jump
    landing = phase_samples(solution, "landing")
    assert solution.q[landing[0], 0] == pytest.approx(TARGET, abs=1e-6)
    assert np.all(np.abs(solution.q[landing, 0] - TARGET) < 1e-6)  # and stays there
    assert motion.handles[0].bind == {"x": "target.x"} and motion.handles[0].position[0] == TARGET
    assert motion.validity["landing_error_m"] < 1e-6


def test_stance_feet_neither_slide_nor_leave_the_floor(jump) -> None:
    _, solution, _ = jump
    model = solution.problem.model
    for name in ("takeoff", "landing"):
        i = phase_samples(solution, name)
        points = contact_points_world(model, solution.q[i])
        for point in ("heel", "toe"):
            p = points[point]
            assert np.max(np.abs(p[:, 1])) < 1e-6, (name, point)  # on the floor
            assert np.ptp(p[:, 0]) < 1e-6, (name, point)  # not sliding


def test_the_floor_pushes_within_its_friction_cone_and_only_in_stance(jump) -> None:
    _, solution, _ = jump
    mu = solution.problem.mu
    for name in ("takeoff", "landing"):
        f = solution.force[phase_samples(solution, name)]  # (S, point, xyz)
        assert np.all(f[:, :, 1] >= -1e-9)
        assert np.all(np.abs(f[:, :, 0].sum(axis=1)) <= mu * f[:, :, 1].sum(axis=1) + 1e-8)
    assert np.all(solution.force[phase_samples(solution, "flight")] == 0.0)


def test_anticipation_and_follow_through(jump) -> None:
    """The centre of mass dips before take-off (a crouch nobody asked for) and after landing."""
    _, solution, motion = jump
    heights = com_heights(solution)
    standing = heights[0]
    assert np.min(heights[phase_samples(solution, "takeoff")]) < standing - 0.005
    assert np.min(heights[phase_samples(solution, "landing")]) < standing - 0.005
    assert motion.validity["com_dip_before_takeoff_m"] > 0.005


def test_in_flight_the_centre_of_mass_falls_at_g(jump) -> None:
    """From the kinematics alone (J a + J' v of the centre of mass), not from the dynamics code path."""
    _, solution, _ = jump
    figure = Figure.of(solution.problem.model)
    q, v, a = ca.SX.sym("q", figure.nq), ca.SX.sym("v", figure.nv), ca.SX.sym("a", figure.nv)
    velocity = figure.com_function()(q, v)[1]
    accel = ca.Function("com_acceleration", [q, v, a], [ca.jtimes(velocity, q, v) + ca.jtimes(velocity, v, a)])
    i = phase_samples(solution, "flight")
    acc = np.array(accel.map(i.size)(solution.q[i].T, solution.v[i].T, solution.a[i].T)).T
    np.testing.assert_allclose(acc[:, :2], np.tile([0.0, -9.81], (i.size, 1)), atol=1e-6)
    # and the sampled heights themselves lie on the parabola of a free fall
    t, y = solution.t[i], com_heights(solution)[i]
    coefficients = np.polyfit(t, y, 2)
    assert coefficients[0] == pytest.approx(-9.81 / 2, rel=2e-3)
    assert np.max(np.abs(np.polyval(coefficients, t) - y)) < 2e-4


def test_validity_figures_and_the_replayed_flight(jump) -> None:
    _, _, motion = jump
    for key in ("dynamics_residual_Nm", "landing_error_m", "resimulated_flight_landing_error_m",
                "resimulated_flight_base_error_m", "resimulated_motion_end_error_m"):
        assert key in motion.validity
    assert motion.validity["dynamics_residual_Nm"] < 1e-6
    assert motion.validity["resimulated_flight_landing_error_m"] < 0.01


def test_the_motion_plays(jump) -> None:
    _, solution, motion = jump
    n = len(motion.times)
    assert np.all(np.diff(motion.times) > 0)
    assert set(motion.coordinates) == set(solution.problem.model.coordinate_names())
    assert {"ankle_motor", "knee_motor", "neck_motor", "contact:heel:tangent_x", "contact:heel:normal",
            "contact:toe:tangent_x", "contact:toe:normal"} <= set(motion.forces)
    assert all(len(b.position) == n == len(b.quaternion) for b in motion.bodies.values())
    assert motion.solver_state == {"structure": solution.transcribed.key, "transcription": "hermite_simpson",
                                   "warm_started": False,  # the primal and dual values stay beside it
                                   "started_from_earlier": False}
    assert len(solution.warm_start().x) == solution.result.x.size


def test_a_heavier_base_changes_the_motion_visibly(jump) -> None:
    _, light, _ = jump
    heavy, _ = solve_jump(LuxoJump(target={"x": TARGET}, base_mass_scale=2.0))
    assert heavy.result.status == "succeeded"
    assert heavy.problem.scaled_model().body("base").mass == pytest.approx(2 * light.problem.model.body("base").mass)
    times = np.linspace(0.0, light.t[-1], 50)
    joints = slice(3, 6)
    gap = max(np.max(np.abs(np.interp(times, light.t, light.q[:, j]) - np.interp(times, heavy.t, heavy.q[:, j])))
              for j in range(6)[joints])
    assert gap > 0.2  # radians: plainly visible


def test_a_contact_margin_keeps_every_held_point_pushing_and_inside_the_cone() -> None:
    """`contact_margin` 1 N: heel and toe each push at least 1 N at every stance sample (the optimum otherwise
    unloads the heel to nothing before take-off), and the tangential force stays mu x 1 N per point inside the
    friction cone; it still lands on the target."""
    solution, _ = solve_jump(LuxoJump(target={"x": TARGET}, contact_margin=1.0))
    assert solution.result.status == "succeeded", solution.result.return_status
    mu = solution.problem.mu
    for name in ("takeoff", "landing"):
        f = solution.force[phase_samples(solution, name)]  # (S, point, xyz)
        assert np.all(f[:, :, 1] >= 1.0 - 1e-6), name
        assert np.all(np.abs(f[:, :, 0].sum(axis=1)) <= mu * (f[:, :, 1].sum(axis=1) - 2 * 1.0) + 1e-8), name
    unloaded = LuxoJump(target={"x": TARGET})
    plain, _ = solve_jump(unloaded)
    assert plain.force[phase_samples(plain, "takeoff")][:, :, 1].min() < 0.5  # without it the heel lets go
    landing = phase_samples(solution, "landing")[0]
    assert solution.q[landing, 0] == pytest.approx(TARGET, abs=1e-6)

"""Ball and free joints in the spacetime engine: quaternion configurations in both transcriptions.

A body on a ball joint at its centre of mass (gravity exerts no moment) turned from rest to rest by
1.5 rad about a tilted axis: for an isotropic body the optimum of int |u|^2 dt is the single-axis
cubic, u(t) = I theta (6 / T^2 - 12 t / T^3) n, cost 12 I^2 theta^2 / T^3 (a critical point of the
Riemannian-cubic problem: the curve lies on a geodesic and its rate is a cubic). Hermite-Simpson holds
it exactly; finite differences converge to it at first order (their one-sided ends). For a body
whose inertia is not isotropic, the optimized torques are fed to the forward simulation and must
bring it to the target at rest (inverse dynamics then forward dynamics is the identity). A free body
tumbling in flight, with no actuator, is an initial value problem: the spacetime solution is the
simulated motion.
"""

import numpy as np
import pytest
from pydantic import ValidationError

from physanim.models.schema import Model
from physanim.simulation import simulate
from physanim.spacetime import solve as engine
from physanim.spacetime.problem import Problem
from physanim.spacetime.validity import resimulate
from physanim.tasks import task_spec_adapter

THETA, T = 1.5, 1.0
AXIS = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
TARGET = np.concatenate([[np.cos(THETA / 2)], np.sin(THETA / 2) * AXIS])
BALL = ["ball_qw", "ball_qx", "ball_qy", "ball_qz"]
AT_REST = {"ball_wx": 0.0, "ball_wy": 0.0, "ball_wz": 0.0}


def rotor(inertia: list[float]) -> dict:
    return {"name": "rotor", "gravity": [0.0, -9.81, 0.0],
            "bodies": [{"name": "rotor", "joint": {"name": "ball", "type": "ball"}, "mass": 2.0, "inertia": inertia}],
            "actuators": [{"name": f"ball_{a}", "joint": "ball", "dof": k, "lower": -100.0, "upper": 100.0}
                          for k, a in enumerate("xyz")]}


def turn(inertia: list[float], steps: int, target: np.ndarray = TARGET) -> Problem:
    return Problem.model_validate({
        "model": rotor(inertia), "phases": [{"name": "turn", "steps": steps, "duration": T}],
        "constraints": [{"type": "pose", "name": "start", "at": "start",
                         "q": dict(zip(BALL, [1.0, 0.0, 0.0, 0.0], strict=True)),
                         "v": AT_REST},
                        {"type": "pose", "name": "end", "at": "end", "q": dict(zip(BALL, target.tolist(), strict=True)),
                         "v": AT_REST}]})


def angle(a: np.ndarray, b: np.ndarray) -> float:
    """The rotation (rad) between two unit quaternions (either sign)."""
    w = float(np.dot(a, b))  # the scalar part of a* b; its vector part:
    u = a[0] * b[1:] - b[0] * a[1:] - np.cross(a[1:], b[1:])
    return float(2 * np.arctan2(np.linalg.norm(u), abs(w)))


def unit_error(q: np.ndarray) -> float:
    return float(np.max(np.abs(np.linalg.norm(q, axis=-1) - 1.0)))


def test_hermite_simpson_turns_an_isotropic_body_along_the_exact_optimum() -> None:
    inertia = 0.2
    solution = engine.solve(turn([inertia] * 3, 16), transcription="hermite_simpson")
    assert solution.result.status == "succeeded"
    exact = inertia * THETA * (6 / T**2 - 12 * solution.t[:, None] / T**3) * AXIS
    np.testing.assert_allclose(solution.u, exact, atol=1e-9)
    assert solution.result.objective == pytest.approx(12 * inertia**2 * THETA**2 / T**3, abs=1e-9)
    assert unit_error(solution.q) < 1e-9
    assert angle(solution.q[-1], TARGET) < 1e-9
    # the rotation stays about the axis: the vector part is parallel to it at every node
    vector = solution.q[:, 1:]
    assert np.max(np.abs(vector - np.outer(vector @ AXIS, AXIS))) < 1e-9


def test_finite_differences_converge_to_the_same_turn_and_stay_unit() -> None:
    inertia, exact = 0.2, 12 * 0.2**2 * THETA**2 / T**3
    errors, reference = [], engine.solve(turn([inertia] * 3, 40), transcription="hermite_simpson")
    for steps in (20, 40):
        solution = engine.solve(turn([inertia] * 3, steps), transcription="finite_differences")
        assert solution.result.status == "succeeded"
        assert unit_error(solution.q) < 1e-9
        assert angle(solution.q[-1], TARGET) < 1e-9
        errors.append(abs(solution.result.objective - exact))
        # the two transcriptions' motions agree at the knots (finite differences to first order)
        at = [int(np.argmin(np.abs(reference.t - t))) for t in solution.t]
        assert max(angle(a, b) for a, b in zip(solution.q, reference.q[at], strict=True)) < 0.5 / steps
    assert 1.7 < errors[0] / errors[1] < 2.3  # first order: the error halves with the step


@pytest.mark.parametrize(("transcription", "steps", "tolerance"),
                         [("hermite_simpson", 20, 3e-5), ("finite_differences", 80, 1e-2)])
def test_the_solved_torques_turn_a_lopsided_body_onto_its_target(transcription: str, steps: int,
                                                                    tolerance: float) -> None:
    """Inverse then forward dynamics: the torques replayed by the simulator (10x finer step) end on the
    target at rest, the gyroscopic terms of an inertia with three different moments included."""
    solution = engine.solve(turn([0.1, 0.2, 0.3], steps), transcription=transcription)
    assert solution.result.status == "succeeded"
    assert unit_error(solution.q) < 1e-9
    replay = resimulate(solution, contact=False)
    assert angle(replay.q[-1], TARGET) < tolerance
    assert np.max(np.abs(replay.v[-1])) < 100 * tolerance
    # and the replay follows the optimized motion all along, not only at its end
    at = [int(np.argmin(np.abs(replay.times - t))) for t in solution.t]
    assert max(angle(a, b) for a, b in zip(replay.q[at], solution.q, strict=True)) < 2 * tolerance


def test_the_target_and_its_negative_are_one_rotation() -> None:
    """q and -q are the same rotation: a pose given either way is the same problem, solved the same
    (the short way round, not 2 pi - theta)."""
    plus = engine.solve(turn([0.2] * 3, 8), transcription="hermite_simpson")
    minus = engine.solve(turn([0.2] * 3, 8, -TARGET), transcription="hermite_simpson")
    assert minus.result.status == "succeeded"
    assert minus.result.objective == pytest.approx(plus.result.objective, abs=1e-9)
    assert max(angle(a, b) for a, b in zip(plus.q, minus.q, strict=True)) < 1e-9


FREE = {"name": "brick", "gravity": [0.0, -9.81, 0.0],
        "bodies": [{"name": "brick", "joint": {"name": "root", "type": "free"}, "mass": 3.0,
                    "inertia": [0.05, 0.1, 0.13]}]}
Q0 = np.array([0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0])
V0 = np.array([1.0, 3.0, 0.5, 0.3, 4.0, 0.2])  # spinning mostly about its middle axis: it tumbles


def tumble(steps: int) -> Problem:
    model = Model.model_validate(FREE)
    return Problem.model_validate({
        "model": FREE, "phases": [{"name": "flight", "steps": steps, "duration": 0.6}],
        "constraints": [{"type": "pose", "name": "thrown", "at": "start",
                         "q": dict(zip(model.coordinate_names(), Q0.tolist(), strict=True)),
                         "v": dict(zip(model.velocity_names(), V0.tolist(), strict=True))}]})


def test_a_free_body_tumbling_in_flight_is_its_simulation() -> None:
    model = Model.model_validate(FREE)
    simulated = simulate(model, duration=0.6, dt=1e-4, q0=Q0, v0=V0, contact=False)
    solution = engine.solve(tumble(20), transcription="hermite_simpson")
    assert solution.result.status == "succeeded"
    assert unit_error(solution.q[:, 3:]) < 1e-9
    assert np.max(np.abs(solution.q[-1, :3] - simulated.q[-1, :3])) < 1e-5
    assert angle(solution.q[-1, 3:], simulated.q[-1, 3:]) < 1e-5
    assert angle(solution.q[0, 3:], simulated.q[0, 3:]) < 1e-12
    # the rotation really tumbles: it turns by more than a radian about a moving axis
    assert angle(solution.q[-1, 3:], Q0[3:]) > 1.0
    coarse = engine.solve(tumble(50), transcription="finite_differences")
    fine = engine.solve(tumble(100), transcription="finite_differences")
    assert unit_error(fine.q[:, 3:]) < 1e-9
    off = [angle(s.q[-1, 3:], simulated.q[-1, 3:]) for s in (coarse, fine)]
    assert off[1] < 0.7 * off[0] and off[1] < 0.02  # first order at its start (a one-sided velocity)


def test_a_quaternion_of_zero_length_names_its_field() -> None:
    spec = {"kind": "spacetime", "model": rotor([0.2] * 3), "phases": [{"name": "turn", "steps": 4, "duration": 1.0}],
            "constraints": [{"type": "pose", "at": "start", "q": dict(zip(BALL, [0.0] * 4, strict=True))}]}
    with pytest.raises(ValidationError, match=r"constraints\[0\] \(pose\): q: the quaternion ball .*zero length"):
        task_spec_adapter.validate_python(spec)
    spec["constraints"][0]["q"] = {"ball_qw": 1.0}
    with pytest.raises(ValidationError, match=r"constraints\[0\].*whole quaternion"):
        task_spec_adapter.validate_python(spec)
    spec["constraints"][0]["q"] = dict(zip(BALL, [1.0, 0.0, 0.0, 0.0], strict=True))
    with pytest.raises(ValidationError, match="bspline: a spline of control points has no quaternions"):
        task_spec_adapter.validate_python(spec | {"transcription": "bspline"})
    assert task_spec_adapter.validate_python(spec).problem().model.nq == 4


def test_contact_acceleration_of_a_figure_with_quaternions_is_the_rate_of_its_contact_velocity() -> None:
    """J a + J' v with q' = G(q) v (the humanoid: a free root and ball hips): what a stance holds at zero."""
    from physanim.dynamics import Figure
    from physanim.models.library import load_model

    figure = Figure.of(load_model("humanoid"))
    rng = np.random.default_rng(3)
    q = figure.normalized(figure.neutral_configuration() + 0.3 * rng.standard_normal(figure.nq))
    v, a = rng.standard_normal(figure.nv), rng.standard_normal(figure.nv)
    rate = figure.configuration_rate_function()

    def contact_velocity(dt: float) -> np.ndarray:
        q_t = q + dt * np.asarray(rate(q, v)).ravel()  # along q' = G(q) v (tangent: normalizing is second order)
        return np.asarray(figure.contact_function()(figure.normalized(q_t), v + dt * a)[1])

    dt = 1e-6
    numeric = (contact_velocity(dt) - contact_velocity(-dt)) / (2 * dt)
    np.testing.assert_allclose(np.asarray(figure.contact_acceleration_function()(q, v, a)), numeric, atol=1e-5)


CORNERS = [(sx * 0.2, -0.05, sz * 0.1) for sx in (-1, 1) for sz in (-1, 1)]
BRICK = {"name": "brick", "gravity": [0.0, -9.81, 0.0],
         "bodies": [{"name": "brick", "joint": {"name": "root", "type": "free"}, "mass": 3.0,
                     "inertia": [0.01, 0.04, 0.04],
                     "contacts": [{"name": f"c{k}", "position": list(p)} for k, p in enumerate(CORNERS)]}]}


@pytest.mark.parametrize("transcription", ["hermite_simpson", "finite_differences"])
def test_a_brick_resting_on_four_corners_is_held_by_six_rows_and_shares_its_weight(transcription: str) -> None:
    """3D contact on a free body: a rigid link flat on four points loses six freedoms, so it is held by six
    rows per node (twelve would repeat each other); turned about the vertical, it stays put, and with the
    contact forces' squares as the cost each corner carries a quarter of its weight."""
    model = Model.model_validate(BRICK)
    yaw = 0.4
    q0 = [0.1, 0.05, -0.2, np.cos(yaw / 2), 0.0, np.sin(yaw / 2), 0.0]
    problem = Problem.model_validate({
        "model": BRICK, "phases": [{"name": "rest", "contacts": [f"c{k}" for k in range(4)], "steps": 6,
                                    "duration": 0.5}],
        "constraints": [{"type": "pose", "at": "start", "q": dict(zip(model.coordinate_names(), q0, strict=True)),
                         "v": {n: 0.0 for n in model.velocity_names()}}],
        "objectives": [{"type": "contact_force_squared"}]})
    solution = engine.solve(problem, transcription=transcription)
    assert solution.result.status == "succeeded"
    assert np.max(np.abs(solution.q - np.array(q0))) < 1e-9
    np.testing.assert_allclose(solution.force[:, :, 1], 3.0 * 9.81 / 4, atol=1e-6)
    np.testing.assert_allclose(solution.force[:, :, [0, 2]], 0.0, atol=1e-6)
    holding = {"hermite_simpson": ("contact_acceleration",), "finite_differences": ("contact_height", "contact_slip")}
    rows = sum(solution.block(name).size for name in holding[transcription])
    nodes = len(solution.transcribed.nodes)
    held = sum(1 for n in solution.transcribed.nodes if n.pinned)
    assert rows == 6 * (nodes if transcription == "hermite_simpson" else held) - (
        0 if transcription == "hermite_simpson" else 3)  # finite differences: no slip rows at the first held node


def test_rotations_carry_across_phases_and_close_a_periodic_motion() -> None:
    """Two phases meet with the rotation continuous (three rows, not the quaternion's four): the isotropic
    turn split in two is still the exact cubic. Then out to the target and back, periodic in the rotation
    (q and -q alike) and its velocity: it ends as it started."""
    inertia = 0.2
    phases = [{"name": "out", "steps": 8, "duration": T / 2}, {"name": "back", "steps": 8, "duration": T / 2}]
    split = Problem.model_validate({**turn([inertia] * 3, 16).model_dump(), "phases": phases})
    solution = engine.solve(split, transcription="hermite_simpson")
    assert solution.result.status == "succeeded"
    assert solution.result.objective == pytest.approx(12 * inertia**2 * THETA**2 / T**3, abs=1e-9)
    assert "continuity" in [b.name for b in solution.transcribed.nlp.blocks]
    assert solution.block("continuity").size == 6  # a rotation's 3 rows and its velocity's 3
    periodic = Problem.model_validate({
        "model": rotor([0.1, 0.2, 0.3]), "phases": phases,
        "constraints": [{"type": "pose", "at": "start", "q": dict(zip(BALL, [1.0, 0.0, 0.0, 0.0], strict=True))},
                        {"type": "pose", "at": "out.end", "q": dict(zip(BALL, TARGET.tolist(), strict=True))},
                        {"type": "periodic", "coordinates": BALL}]})
    for transcription in ("hermite_simpson", "finite_differences"):
        solution = engine.solve(periodic, transcription=transcription)
        assert solution.result.status == "succeeded"
        assert unit_error(solution.q) < 1e-9
        assert angle(solution.q[-1], solution.q[0]) < 1e-9
        middle = int(np.argmin(np.abs(solution.t - T / 2)))
        assert angle(solution.q[middle], TARGET) < 1e-9
        if transcription == "hermite_simpson":  # (finite differences hold their one-sided end velocities equal)
            assert np.max(np.abs(solution.v[-1] - solution.v[0])) < 1e-9

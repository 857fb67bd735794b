"""The seed's particle: exact answers from an independent KKT solve, and the continuous optimum."""

import numpy as np
import pytest

from physanim.spacetime.particle import ParticleProblem, resimulate_end_error, solve, solve_particle


def spec(**fields: object) -> ParticleProblem:
    base = {"mass": 3.0, "start": 0.5, "end": 2.5, "duration": 2.0, "steps": 60}
    return ParticleProblem(**{**base, **fields})


def kkt_reference(s: ParticleProblem) -> tuple[np.ndarray, np.ndarray]:
    """The same quadratic problem written out by hand in numpy and solved as one dense KKT system.

    Variables z = (x_0 .. x_{n+1}, f_1 .. f_n); minimize sum f^2 subject to the seed's constraints.
    """
    n, m, g = s.steps, s.mass, s.gravity
    h = s.duration / (n - 1)
    nx = n + 2
    rows, rhs = [], []

    def constraint(coefficients: dict[int, float], value: float) -> None:
        r = np.zeros(nx + n)
        for column, coefficient in coefficients.items():
            r[column] += coefficient
        rows.append(r)
        rhs.append(value)

    constraint({1: 1.0}, s.start)  # c_a: x_1 = a
    constraint({n: 1.0}, s.end)  # c_b: x_n = b
    for i in range(1, n + 1):  # c_i: m (x_{i+1} - 2 x_i + x_{i-1}) / h^2 - f_i = m g
        constraint({i - 1: m / h**2, i: -2 * m / h**2, i + 1: m / h**2, nx + i - 1: -1.0}, m * g)
    if s.rest_at_ends:
        constraint({1: 1 / h, 0: -1 / h}, 0.0)
        constraint({n + 1: 1 / h, n: -1 / h}, 0.0)
    A, b = np.array(rows), np.array(rhs)
    Q = np.zeros((nx + n, nx + n))
    Q[nx:, nx:] = 2 * np.eye(n)
    K = np.block([[Q, A.T], [A, np.zeros((len(b), len(b)))]])
    z = np.linalg.solve(K, np.concatenate([np.zeros(nx + n), b]))[: nx + n]
    return z[1:n + 1], z[nx:]


@pytest.mark.parametrize("solver", ["ipopt", "seed-sqp"])
@pytest.mark.parametrize("rest", [True, False])
@pytest.mark.parametrize("gravity", [0.0, -9.81])
def test_discrete_solution_is_the_kkt_solution(solver: str, rest: bool, gravity: float) -> None:
    s = spec(solver=solver, rest_at_ends=rest, gravity=gravity)
    motion = solve(s)
    x_ref, f_ref = kkt_reference(s)
    assert motion.result.status == "succeeded"
    np.testing.assert_allclose(motion.x, x_ref, atol=1e-8, rtol=0)
    np.testing.assert_allclose(motion.f, f_ref, atol=1e-8, rtol=0)


def test_converges_to_the_continuous_optimum() -> None:
    """x = a + D (3 s^2 - 2 s^3), f = m D (6 - 12 s) / T^2, R h -> 12 m^2 D^2 / T^3, first order in h."""
    m, a, D, T = 3.0, 0.5, 2.0, 2.0
    errors = []
    for n in (50, 200, 800):
        motion = solve(spec(steps=n))
        t = motion.times
        s = t / T
        x_err = np.max(np.abs(np.array(motion.x) - (a + D * (3 * s**2 - 2 * s**3))))
        f_err = np.max(np.abs(np.array(motion.f) - m * D * (6 - 12 * s) / T**2))
        R_h = motion.result.objective * T / (n - 1)
        errors.append((x_err, f_err, abs(R_h / (12 * m**2 * D**2 / T**3) - 1)))
    for coarse, fine in zip(errors, errors[1:], strict=False):
        for e_coarse, e_fine in zip(coarse, fine, strict=True):
            assert e_fine < e_coarse / 3.5  # first order: 4x finer grid, about 4x smaller error
    x_err, f_err, R_err = errors[-1]
    assert x_err < 1e-3 * D and f_err < 2e-2 * m * D / T**2 * 6 and R_err < 5e-3


def test_gravity_adds_the_constant_force_m_g() -> None:
    m, g = 3.0, -9.81
    f0 = np.array(solve(spec(gravity=0.0)).f)
    fg = np.array(solve(spec(gravity=g)).f)
    np.testing.assert_allclose(fg - f0, np.full_like(f0, -m * g), atol=1e-8)


@pytest.mark.parametrize("gravity", [0.0, -9.81])
def test_positions_only_is_ballistic(gravity: float) -> None:
    motion = solve(spec(rest_at_ends=False, gravity=gravity))
    np.testing.assert_allclose(motion.f, 0.0, atol=1e-8)
    x, t = np.array(motion.x), motion.times
    acceleration = np.diff(x, 2) / (t[1] - t[0]) ** 2
    np.testing.assert_allclose(acceleration, gravity, atol=1e-6)
    assert x[0] == pytest.approx(0.5, abs=1e-10) and x[-1] == pytest.approx(2.5, abs=1e-10)


def test_seed_sqp_agrees_with_ipopt_in_one_iteration() -> None:
    ipopt = solve(spec(steps=300, gravity=-9.81, solver="ipopt"))
    sqp = solve(spec(steps=300, gravity=-9.81, solver="seed-sqp"))
    assert sqp.result.iterations == 1 and sqp.result.status == "succeeded"
    np.testing.assert_allclose(sqp.x, ipopt.x, atol=1e-8, rtol=0)
    np.testing.assert_allclose(sqp.f, ipopt.f, atol=1e-8, rtol=0)
    assert sqp.result.objective == pytest.approx(ipopt.result.objective, rel=1e-10)


def test_force_bound_is_respected_or_reported_infeasible() -> None:
    """Rest to rest over D in T needs at least the bang-bang force 4 m D / T^2 = 6 N here."""
    bound = 6.6
    free = solve(spec(steps=200))
    bounded = solve(spec(steps=200, max_force=bound))
    assert bounded.result.status == "succeeded"
    assert np.max(np.abs(bounded.f)) <= bound * (1 + 1e-7)
    assert np.max(np.abs(free.f)) > bound  # so the bound is really active
    assert bounded.result.objective > free.result.objective
    too_weak = solve(spec(steps=200, max_force=5.4))
    assert too_weak.result.status == "infeasible"
    assert too_weak.violated and too_weak.violated[0].size > 1e-3
    assert {v.name for v in too_weak.violated} <= {"start", "end", "dynamics", "rest_start", "rest_end"}


def test_validity_resimulation_converges() -> None:
    coarse = solve(spec(steps=50)).validity
    fine = solve(spec(steps=400)).validity
    assert fine["resimulated_end_error_m"] < coarse["resimulated_end_error_m"] / 10
    assert fine["dynamics_residual_N"] < 1e-8


def stepwise_end(p: ParticleProblem, x: np.ndarray, f: np.ndarray, refine: int) -> float:
    """The same replay one fine step at a time (velocity Verlet), as the check used to run it."""
    h = p.duration / (p.steps - 1)
    fine = np.linspace(0.0, p.duration, (p.steps - 1) * refine + 1)
    accel = np.interp(fine, np.arange(p.steps) * h, f) / p.mass + p.gravity
    dt, position, velocity = fine[1] - fine[0], x[1], (x[2] - x[0]) / (2 * h)
    for k in range(fine.size - 1):
        position += velocity * dt + 0.5 * accel[k] * dt**2
        velocity += 0.5 * (accel[k] + accel[k + 1]) * dt
    return abs(position - p.end)


def test_the_replay_in_closed_form_is_the_step_by_step_one() -> None:
    """The validity replay sums velocity Verlet in closed form: the same end as stepping (to rounding) on
    random forces, and under a constant force the exact x0 + v0 T + a T^2 / 2 (Verlet is exact there)."""
    rng = np.random.default_rng(3)
    p = ParticleProblem(steps=60, mass=2.0, gravity=-9.81, end=0.4)
    x, f = rng.normal(size=62), rng.normal(scale=5.0, size=60)
    assert resimulate_end_error(p, x, f, refine=7) == pytest.approx(stepwise_end(p, x, f, 7), rel=1e-9, abs=1e-12)
    x = np.array([0.0, 0.05, 0.02, *np.zeros(59)])  # starts at 0.05 m with v0 = 0.02 / (2 h), the central difference
    h = p.duration / (p.steps - 1)
    v0, a = (x[2] - x[0]) / (2 * h), 3.0 / p.mass + p.gravity
    exact = x[1] + v0 * p.duration + 0.5 * a * p.duration**2
    assert resimulate_end_error(p, x, np.full(60, 3.0), refine=10) == pytest.approx(abs(exact - p.end), rel=1e-12)


@pytest.mark.parametrize("solver", ["ipopt", "seed-sqp"])
def test_stop_flag_cancels_the_solve(solver: str) -> None:
    result, _, _ = solve_particle(spec(solver=solver, max_force=None), should_stop=lambda: True)
    assert result.status == "cancelled"
    assert result.return_status == "User_Requested_Stop"


def test_progress_is_reported_per_iteration() -> None:
    seen = []
    solve(spec(max_force=6.6, steps=100), report=seen.append)
    assert len(seen) > 3
    assert [p.iteration for p in seen] == list(range(len(seen)))
    assert seen[-1].constraint_violation < 1e-6

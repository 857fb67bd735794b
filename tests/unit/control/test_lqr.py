"""The LQR tools against exact answers: the stationary Riccati gain (scipy's DARE), a box QP solved by
enumeration, and iLQR on a linear plant, where one Riccati pass is already the optimum."""

import itertools

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are

from physanim.control.lqr import box_qp, ilqr, riccati

DT = 0.01
A = np.array([[1.0, DT], [0.0, 1.0]])  # a unit mass on a line, zero-order hold
B = np.array([[0.5 * DT**2], [DT]])
Q, R = np.diag([10.0, 1.0]) * DT, np.array([[0.1]]) * DT


def test_a_long_horizon_gives_the_stationary_gain_of_the_algebraic_riccati_equation() -> None:
    N = 4000
    K, d, expected = riccati(np.repeat(A[None], N, 0), np.repeat(B[None], N, 0), Q, R, np.zeros((2, 2)))
    S = solve_discrete_are(A, B, Q, R)
    K_are = np.linalg.solve(R + B.T @ S @ B, B.T @ S @ A)
    np.testing.assert_allclose(K[0], K_are, rtol=1e-8)
    assert np.all(d == 0) and expected == 0.0  # no linear terms: nothing to correct
    assert np.max(np.abs(np.linalg.eigvals(A - B @ K[0]))) < 1  # and the loop it closes is stable


def test_the_box_qp_finds_the_constrained_minimum() -> None:
    rng = np.random.default_rng(7)
    for _ in range(50):
        M = rng.normal(size=(3, 3))
        H, g = M @ M.T + 0.1 * np.eye(3), rng.normal(size=3) * 3
        lower, upper = -rng.uniform(0.1, 1.0, 3), rng.uniform(0.1, 1.0, 3)
        d, free = box_qp(H, g, lower, upper, np.zeros(3))
        # the minimum over every face of the box: free entries solve their equations, the rest sit on a bound
        best = np.inf
        for faces in itertools.product((None, "lower", "upper"), repeat=3):
            x = np.array([lower[i] if f == "lower" else upper[i] if f == "upper" else 0.0 for i, f in enumerate(faces)])
            open_ = [i for i, f in enumerate(faces) if f is None]
            if open_:
                fixed = [i for i in range(3) if i not in open_]
                x[open_] = np.linalg.solve(H[np.ix_(open_, open_)], -(g[open_] + H[np.ix_(open_, fixed)] @ x[fixed]))
            if np.all(x >= lower - 1e-12) and np.all(x <= upper + 1e-12):
                best = min(best, 0.5 * x @ H @ x + g @ x)
        assert 0.5 * d @ H @ d + g @ d == pytest.approx(best, abs=1e-9)
        assert np.all(d >= lower) and np.all(d <= upper)
        assert not np.any(~free & (d > lower + 1e-9) & (d < upper - 1e-9))  # what gets no feedback is on a bound


def test_ilqr_on_a_linear_plant_is_the_lqr_optimum() -> None:
    """x_ref a ramp the plant cannot quite follow; the optimum of the quadratic cost is one Riccati pass away,
    and the cost then stands still (the stopping rule)."""
    N = 200
    X_ref = np.stack([np.linspace(0.0, 1.0, N + 1), np.zeros(N + 1)], axis=1)
    U_ref = np.zeros((N, 1))

    def rollout(x0, X, U, K):  # noqa: ANN001, ANN202
        xs, us = [np.asarray(x0, dtype=float)], []
        for k in range(N):
            u = U[k] + K[k] @ (X[k] - xs[-1])
            us.append(u)
            xs.append(A @ xs[-1] + B @ u)
        return np.array(xs), np.array(us)

    def jacobians(X, U):  # noqa: ANN001, ANN202
        return np.repeat(A[None], len(U), 0), np.repeat(B[None], len(U), 0)

    Qf = np.diag([100.0, 10.0])
    design = ilqr(rollout, jacobians, np.zeros(2), X_ref, U_ref, Q, R, Qf, iterations=10)
    assert design.iterations <= 2 and len(design.history) >= 2
    # the optimum of the same cost, solved as one least-squares problem over the controls
    Phi = np.zeros((N + 1, 2, N))  # x_k = Phi_k u (from x0 = 0)
    for k in range(1, N + 1):
        Phi[k] = A @ Phi[k - 1]
        Phi[k][:, k - 1] += B[:, 0]
    rows = [np.sqrt(np.diag(Q))[:, None] * Phi[k] for k in range(N)] + [np.sqrt(np.diag(Qf))[:, None] * Phi[N]]
    target = [np.sqrt(np.diag(Q)) * X_ref[k] for k in range(N)] + [np.sqrt(np.diag(Qf)) * X_ref[N]]
    M = np.vstack(rows + [np.sqrt(R[0, 0]) * np.eye(N)])
    u_best = np.linalg.lstsq(M, np.concatenate(target + [np.zeros(N)]), rcond=None)[0]
    np.testing.assert_allclose(design.U[:, 0], u_best, atol=1e-6)

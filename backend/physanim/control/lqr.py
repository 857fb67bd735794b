"""Linear-quadratic regulators about a trajectory of a discrete-time plant x_{k+1} = f(x_k, u_k).

- `riccati`: the time-varying LQR of a linearized trajectory (A_k, B_k), by the backward Riccati
  recursion (over a long enough final stretch at rest its gains settle to the stationary LQR, which
  holds the final pose), with controls kept in their box when asked (`box_qp`).
- `ilqr`: iterative LQR (Li & Todorov 2004; Tassa, Erez & Todorov 2012): a nominal trajectory of the
  plant itself near a reference, found by alternating the Riccati pass on the plant's Jacobians with
  a line-searched rollout under the new feedback. A reference from another model of the world (a
  spacetime optimum that holds its feet exactly on the floor, an inverse-dynamics motion) is not
  a trajectory of a penalty-contact simulation; its iLQR nominal is, and the gains of the last pass
  are the time-varying LQR about it.

The plant is given as two compiled batch functions, so no Python loop runs per time step except the
Riccati pass: `rollout(x0, X_nom, U_nom, K) -> (X, U)` applies u_k = U_nom_k + K_k (X_nom_k - x_k)
(clipped by the plant) step after step, and `jacobians(X, U) -> (A, B)` linearizes every step at once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

ALPHAS = (1.0, 0.5, 0.25, 0.1, 0.03)
Rollout = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
Jacobians = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def riccati(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, Qf: np.ndarray,
            q: np.ndarray | None = None, r: np.ndarray | None = None, qf: np.ndarray | None = None,
            regularization: float = 0.0, bounds: tuple[np.ndarray, np.ndarray] | None = None,
            ) -> tuple[np.ndarray, np.ndarray, float]:
    """Backward pass over N steps: gains K (N, nu, nx) and feed-forward corrections d (N, nu) minimizing
    sum_k (dx'Q dx/2 + q'dx + du'R du/2 + r'du) + dx_N'Qf dx_N/2 + qf'dx_N on dx_{k+1} = A_k dx_k + B_k du_k,
    with du_k = d_k - K_k dx_k; and the predicted cost change (negative for a descent direction).
    Q, R: (nx, nx), (nu, nu) or per step (N, ., .); q, r: per step linear terms (zero by default).
    bounds: per step (N, nu) limits on d (the controls' limits less the nominal's): d then solves a box QP
    and a control held at its limit gets no feedback (box-DDP, Tassa, Mansard & Todorov 2014)."""
    N, nx, nu = A.shape[0], A.shape[1], B.shape[2]
    Qs = np.broadcast_to(Q, (N, nx, nx))
    Rs = np.broadcast_to(R, (N, nu, nu))
    q = np.zeros((N, nx)) if q is None else q
    r = np.zeros((N, nu)) if r is None else r
    S, s = Qf.copy(), (np.zeros(nx) if qf is None else qf.copy())
    K, d = np.zeros((N, nu, nx)), np.zeros((N, nu))
    expected = 0.0
    eye = np.eye(nu) * regularization
    for k in range(N - 1, -1, -1):
        a, b = A[k], B[k]
        SB = S @ b
        Quu = Rs[k] + b.T @ SB + eye
        Quu = 0.5 * (Quu + Quu.T)
        Qux = SB.T @ a
        Qu = r[k] + b.T @ s
        Qx = q[k] + a.T @ s
        np.linalg.cholesky(Quu)  # raises LinAlgError when not positive definite
        if bounds is None:
            d[k] = -np.linalg.solve(Quu, Qu)
            free = np.ones(nu, dtype=bool)
        else:
            d[k], free = box_qp(Quu, Qu, bounds[0][k], bounds[1][k], d[k + 1] if k + 1 < N else np.zeros(nu))
        if free.any():
            K[k][free] = np.linalg.solve(Quu[np.ix_(free, free)], Qux[free])
        Kk, dk = K[k], d[k]
        Qxx = Qs[k] + a.T @ S @ a
        S = Qxx + Kk.T @ Quu @ Kk - Kk.T @ Qux - Qux.T @ Kk
        S = 0.5 * (S + S.T)
        s = Qx - Kk.T @ Qu - Kk.T @ Quu @ dk + Qux.T @ dk
        expected += float(dk @ Qu + 0.5 * dk @ Quu @ dk)
    return K, d, expected


def box_qp(H: np.ndarray, g: np.ndarray, lower: np.ndarray, upper: np.ndarray, start: np.ndarray,
           iterations: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """min d'Hd/2 + g'd over lower <= d <= upper by projected Newton on the free set; (d, free set)."""
    d = np.clip(start, lower, upper)
    free = np.ones(len(g), dtype=bool)
    for _ in range(iterations):
        grad = g + H @ d
        clamped = ((d <= lower + 1e-12) & (grad > 0)) | ((d >= upper - 1e-12) & (grad < 0))
        free = ~clamped
        step = np.zeros_like(d)
        if free.any():
            step[free] = -np.linalg.solve(H[np.ix_(free, free)], grad[free])
        value = 0.5 * d @ H @ d + g @ d
        for alpha in (1.0, 0.5, 0.25, 0.1, 0.01):
            trial = np.clip(d + alpha * step, lower, upper)
            if 0.5 * trial @ H @ trial + g @ trial <= value:
                break
        else:
            break
        if np.max(np.abs(trial - d)) < 1e-10:
            d = trial
            break
        d = trial
    grad = g + H @ d
    free = ~(((d <= lower + 1e-12) & (grad > 0)) | ((d >= upper - 1e-12) & (grad < 0)))
    return d, free


@dataclass
class Design:
    """A nominal trajectory of the plant and the time-varying LQR about it."""

    X: np.ndarray  # (N+1, nx) nominal states
    U: np.ndarray  # (N, nu) nominal controls
    K: np.ndarray  # (N, nu, nx) feedback gains: u = U_k + K_k (X_k - x)
    cost: float
    iterations: int
    history: list[float]  # the cost after each accepted iteration


def ilqr(rollout: Rollout, jacobians: Jacobians, x0: np.ndarray, X_ref: np.ndarray, U_ref: np.ndarray,
         Q: np.ndarray, R: np.ndarray, Qf: np.ndarray, *, K0: np.ndarray | None = None, iterations: int = 30,
         limits: tuple[np.ndarray, np.ndarray] | None = None, start: tuple[np.ndarray, np.ndarray] | None = None,
         tol: float = 1e-4, should_stop: Callable[[], bool] = lambda: False,
         on_iteration: Callable[[int, float], None] = lambda k, c: None) -> Design:
    """iLQR from the reference's own controls (with the gains K0 about the reference, if given, so the first
    rollout already tracks): cost sum (x - x_ref)'Q(x - x_ref)/2 + (u - u_ref)'R(u - u_ref)/2 plus the
    terminal Qf term (Q: (nx, nx), or one per step); `start`: the nominal (X, U) the first rollout's gains
    K0 are about, by default the reference; `limits` (nu,) each: the controls' box, which the corrections
    respect. Stops when an iteration lowers the cost by less than `tol` (relative)."""
    N, nu, nx = U_ref.shape[0], U_ref.shape[1], X_ref.shape[1]
    K = np.zeros((N, nu, nx)) if K0 is None else K0
    Qs = np.broadcast_to(Q, (N, nx, nx))
    X, U = rollout(x0, *(start or (X_ref, U_ref)), K)

    def cost(X: np.ndarray, U: np.ndarray) -> float:
        dx, du = X[:-1] - X_ref[:-1], U - U_ref
        e = X[-1] - X_ref[-1]
        return float(0.5 * np.einsum("ki,kij,kj->", dx, Qs, dx) + 0.5 * np.einsum("ki,ij,kj->", du, R, du)
                     + 0.5 * e @ Qf @ e)

    J = cost(X, U)
    history, done, mu = [J], 0, 0.0
    for it in range(iterations):
        if should_stop() or not np.isfinite(J):
            break
        A, B = jacobians(X[:-1], U)
        dx, du = X[:-1] - X_ref[:-1], U - U_ref
        try:
            bounds = None if limits is None else (limits[0] - U, limits[1] - U)
            K_new, d, expected = riccati(A, B, Q, R, Qf, q=np.einsum("kij,kj->ki", Qs, dx), r=du @ R,
                                         qf=Qf @ (X[-1] - X_ref[-1]), regularization=mu, bounds=bounds)
        except np.linalg.LinAlgError:
            mu = max(1e-6, 10 * mu)
            continue
        accepted = False
        for alpha in ALPHAS:
            X_try, U_try = rollout(x0, X, U + alpha * d, K_new)
            J_try = cost(X_try, U_try)
            if np.isfinite(J_try) and J_try < J:
                accepted = True
                break
        done = it + 1
        if not accepted:
            mu = max(1e-6, 10 * mu)
            if mu > 1e6:
                break
            continue
        mu = mu / 10 if mu > 1e-6 else 0.0
        improvement = (J - J_try) / max(J, 1e-12)
        X, U, K, J = X_try, U_try, K_new, J_try
        history.append(J)
        on_iteration(done, J)
        if improvement < tol:
            break
    # the gains about the final nominal (the last accepted pass's are about the one before it)
    A, B = jacobians(X[:-1], U)
    K, _, _ = riccati(A, B, Q, R, Qf, bounds=None if limits is None else (limits[0] - U, limits[1] - U))
    return Design(X, U, K, J, done, history)

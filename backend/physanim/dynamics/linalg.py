"""Dense symmetric positive-definite solves on lists of scalars (numbers or symbols).

The factorization is Featherstone's L^T D L (RBDA section 6.5), eliminating the last DOF first:
for a mass matrix whose coordinates are numbered parents first it creates no fill-in, and the
exact zeros of unrelated branches stay Python zeros that never enter an expression.
"""

from __future__ import annotations

from physanim.dynamics.spatial import Scalar, div, mul, sub


def _zero(x: Scalar) -> bool:
    return isinstance(x, (int, float)) and x == 0


def ltdl(H: list[list[Scalar]]) -> tuple[list[list[Scalar]], list[Scalar]]:
    """H = L^T diag(d) L with L unit lower triangular; reads the lower triangle of H only."""
    n = len(H)
    A = [[H[i][j] for j in range(i + 1)] for i in range(n)]
    for k in reversed(range(n)):
        for i in reversed(range(k)):  # descending, so row k's entries left of i are still the original ones
            if _zero(A[k][i]):
                continue
            a = div(A[k][i], A[k][k])
            for j in range(i + 1):
                if not _zero(A[k][j]):
                    A[i][j] = sub(A[i][j], mul(a, A[k][j]))
            A[k][i] = a
    return A, [A[k][k] for k in range(n)]


def ltdl_solve(L: list[list[Scalar]], d: list[Scalar], b: list[Scalar]) -> list[Scalar]:
    """x with L^T diag(d) L x = b."""
    n = len(b)
    y = list(b)
    for k in reversed(range(n)):
        for i in range(k + 1, n):
            if not _zero(L[i][k]):
                y[k] = sub(y[k], mul(L[i][k], y[i]))
    x = [div(y[k], d[k]) for k in range(n)]
    for k in range(n):
        for i in range(k):
            if not _zero(L[k][i]):
                x[k] = sub(x[k], mul(L[k][i], x[i]))
    return x


def spd_solve(H: list[list[Scalar]], b: list[Scalar]) -> list[Scalar]:
    """x with H x = b for a symmetric positive-definite H."""
    L, d = ltdl(H)
    return ltdl_solve(L, d, b)


def spd_inverse(H: list[list[Scalar]]) -> list[list[Scalar]]:
    """H^-1 for a small symmetric positive-definite H (a ball joint's 3x3 D in the ABA)."""
    L, d = ltdl(H)
    n = len(H)
    cols = [ltdl_solve(L, d, [1.0 if r == c else 0.0 for r in range(n)]) for c in range(n)]
    return [[cols[c][r] for c in range(n)] for r in range(n)]

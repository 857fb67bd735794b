"""One time step of (q, v) under accelerations a(q, v): semi-implicit Euler and classical RK4.

Both work on lists of scalars, so a step is a CasADi expression that compiles to one C function.
Positions follow dq/dt = G(q) v (quaternions included); quaternions are renormalized at the end
of each step, and mid-step ones need not be unit since the dynamics divide by their norm.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

from physanim.dynamics.articulation import Articulation
from physanim.dynamics.joints import configuration_rate, normalize_quaternions
from physanim.dynamics.spatial import Scalar

Accelerations = Callable[[list[Scalar], list[Scalar]], list[Scalar]]
IntegratorName = Literal["euler", "rk4"]


def _axpy(x: list[Scalar], h: float, d: list[Scalar]) -> list[Scalar]:
    return [xi + h * di for xi, di in zip(x, d, strict=True)]


def semi_implicit_euler(
    art: Articulation, accel: Accelerations, q: list[Scalar], v: list[Scalar], dt: float
) -> tuple[list[Scalar], list[Scalar]]:
    """v+ = v + dt a(q, v); q+ = q + dt G(q) v+ (symplectic for conservative forces)."""
    v1 = _axpy(v, dt, accel(q, v))
    q1 = _axpy(q, dt, configuration_rate(art.links, art.nq, q, v1))
    return normalize_quaternions(art.links, q1), v1


def rk4(
    art: Articulation, accel: Accelerations, q: list[Scalar], v: list[Scalar], dt: float
) -> tuple[list[Scalar], list[Scalar]]:
    """Classical fourth-order Runge-Kutta on (q, v)."""

    def rate(qs: list[Scalar], vs: list[Scalar]) -> tuple[list[Scalar], list[Scalar]]:
        return configuration_rate(art.links, art.nq, qs, vs), accel(qs, vs)

    k1q, k1v = rate(q, v)
    k2q, k2v = rate(_axpy(q, dt / 2, k1q), _axpy(v, dt / 2, k1v))
    k3q, k3v = rate(_axpy(q, dt / 2, k2q), _axpy(v, dt / 2, k2v))
    k4q, k4v = rate(_axpy(q, dt, k3q), _axpy(v, dt, k3v))

    def combine(x: list[Scalar], a: list, b: list, c: list, d: list) -> list[Scalar]:
        return [xi + dt / 6 * (ai + 2 * bi + 2 * ci + di) for xi, ai, bi, ci, di in zip(x, a, b, c, d, strict=True)]

    return normalize_quaternions(art.links, combine(q, k1q, k2q, k3q, k4q)), combine(v, k1v, k2v, k3v, k4v)


INTEGRATORS: dict[str, Callable] = {"euler": semi_implicit_euler, "rk4": rk4}

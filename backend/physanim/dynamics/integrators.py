"""One time step of (q, v) under accelerations a(q, v): semi-implicit Euler and classical RK4.

The integrators see three vector functions (configuration rate dq/dt = G(q) v, accelerations,
quaternion renormalization) on CasADi columns, SX or MX alike: with SX the step inlines into
one expression, with MX it calls the SX functions (RK4 then generates the dynamics' C code once
instead of four times). Quaternions are renormalized at the end of each step; mid-step ones
need not be unit, since the dynamics divide by their norm.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Literal

Vector = Any  # casadi SX or MX column
Rate = Callable[[Vector, Vector], Vector]
Normalize = Callable[[Vector], Vector]
IntegratorName = Literal["euler", "rk4"]


def semi_implicit_euler(rate: Rate, accel: Rate, normalize: Normalize, q: Vector, v: Vector,
                        dt: float) -> tuple[Vector, Vector]:
    """v+ = v + dt a(q, v); q+ = q + dt G(q) v+ (symplectic for conservative forces)."""
    v1 = v + dt * accel(q, v)
    return normalize(q + dt * rate(q, v1)), v1


def rk4(rate: Rate, accel: Rate, normalize: Normalize, q: Vector, v: Vector, dt: float) -> tuple[Vector, Vector]:
    """Classical fourth-order Runge-Kutta on (q, v)."""
    k1q, k1v = rate(q, v), accel(q, v)
    q2, v2 = q + dt / 2 * k1q, v + dt / 2 * k1v
    k2q, k2v = rate(q2, v2), accel(q2, v2)
    q3, v3 = q + dt / 2 * k2q, v + dt / 2 * k2v
    k3q, k3v = rate(q3, v3), accel(q3, v3)
    q4, v4 = q + dt * k3q, v + dt * k3v
    k4q, k4v = rate(q4, v4), accel(q4, v4)
    q1 = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
    return normalize(q1), v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)


INTEGRATORS: dict[str, Callable[..., tuple[Vector, Vector]]] = {"euler": semi_implicit_euler, "rk4": rk4}

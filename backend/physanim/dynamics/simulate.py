"""Simulation: one step as a casadi.Function, rolled out by its mapaccum compiled to C.

Never one numpy call per step: a casadi call with numpy arguments costs about 100 us, a
compiled step of a planar figure well under 1 us. The rollout's C code is cached on disk by
its hash (see compile.py), so only the first simulation of a model pays for gcc.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from physanim.dynamics import functions as fn
from physanim.dynamics.api import ArrayLike, neutral_configuration
from physanim.dynamics.articulation import articulation
from physanim.dynamics.compile import compile_function
from physanim.dynamics.integrators import IntegratorName
from physanim.models.schema import GroundContact, Model

MAX_STEPS = 10_000_000


@dataclass(frozen=True)
class Trajectory:
    """A simulated motion, sampled at every time step."""

    times: np.ndarray  # (N+1,) s
    q: np.ndarray  # (N+1, nq) generalized coordinates
    v: np.ndarray  # (N+1, nv) generalized velocities
    controls: np.ndarray  # (N, nu) actuator controls held over each step, as given (the step clips them)
    contact_forces: np.ndarray  # (N+1, n_contacts, 3) ground force on each contact point, world frame (N)
    contact_names: tuple[str, ...]


def step_function(model: Model, *, dt: float, integrator: IntegratorName = "rk4", contact: bool = True,
                  ground: GroundContact | None = None, compiled: bool = False) -> ca.Function:
    """The step (x, u) -> (x_next, contact_force) with x = [q; v]; compiled to C when asked (and possible)."""
    step = fn.step_function(articulation(model), (ground or model.ground) if contact else None, float(dt), integrator)
    return compile_function(step) if compiled else step


class Rollout:
    """N steps of a step function: its mapaccum over CHUNK steps (compiled: the loop runs in C), driven
    chunk after chunk through Function.buffer(), writing straight into the result arrays.

    The controls are padded with zeros to whole chunks; the padded steps are computed and dropped.
    """

    CHUNK = 128

    def __init__(self, step: ca.Function, *, compiled: bool = True):
        self.nx, self.nu = step.size1_in(0), step.size1_in(1)
        self.nc = step.size2_out(1)
        chunk = step.mapaccum("rollout", self.CHUNK)
        self.function = compile_function(chunk) if compiled else chunk

    def __call__(self, x0: ArrayLike, controls: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States after each step (N, nx) and contact forces at the start of each step (N, n_c, 3)."""
        n, k = controls.shape[0], self.CHUNK
        chunks = -(-n // k)
        U = np.zeros((chunks * k, self.nu))
        U[:n] = controls
        X = np.empty((chunks * k, self.nx))
        F = np.empty((chunks * k, self.nc, 3))
        x = np.array(x0, dtype=float)
        buffer, evaluate = self.function.buffer()
        for c in range(chunks):
            rows = slice(c * k, (c + 1) * k)
            buffer.set_arg(0, memoryview(x))
            buffer.set_arg(1, memoryview(U[rows]))
            buffer.set_res(0, memoryview(X[rows]))
            if self.nc:
                buffer.set_res(1, memoryview(F[rows]))
            evaluate()
            x = X[(c + 1) * k - 1].copy()
        return X[:n], F[:n]


def rollout(
    step: ca.Function, x0: ArrayLike, controls: ArrayLike, *, compiled: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Run `step` from x0 under controls (N, nu): states after each step (N, nx), contact forces (N, n_c, 3)."""
    U = np.asarray(controls, dtype=float)
    return Rollout(step, compiled=compiled)(x0, U if U.ndim == 2 else U.reshape(-1, step.size1_in(1)))


def simulate(model: Model, *, duration: float, dt: float, q0: ArrayLike | None = None, v0: ArrayLike | None = None,
             controls: ArrayLike | None = None, integrator: IntegratorName = "rk4", contact: bool = True,
             ground: GroundContact | None = None, compiled: bool = True) -> Trajectory:
    """Simulate from (q0, v0) for `duration` seconds in steps of `dt`.

    controls: actuator controls, (N, nu) one row per step (zero-order hold), or (nu,) held
    throughout, or None for none. N = round(duration / dt). contact: the ground plane y = 0 with
    the model's (or the given) spring-damper and friction.
    """
    if dt <= 0 or duration <= 0:
        raise ValueError("duration and dt must be positive (s)")
    n = int(round(duration / dt))
    if not 1 <= n <= MAX_STEPS:
        raise ValueError(f"{n} steps; between 1 and {MAX_STEPS} are allowed")
    q0 = neutral_configuration(model) if q0 is None else np.asarray(q0, dtype=float)
    v0 = np.zeros(model.nv) if v0 is None else np.asarray(v0, dtype=float)
    if q0.shape != (model.nq,) or v0.shape != (model.nv,):
        raise ValueError(f"q0 needs {model.nq} entries and v0 {model.nv}; got {q0.shape} and {v0.shape}")
    u = np.zeros((n, model.nu)) if controls is None else np.asarray(controls, dtype=float)
    if u.ndim == 1:
        u = np.broadcast_to(u, (n, model.nu))
    if u.shape != (n, model.nu):
        raise ValueError(f"controls must be ({n}, {model.nu}), a row per step and a column per actuator; got {u.shape}")
    used_ground = (ground or model.ground) if contact else None
    step = step_function(model, dt=dt, integrator=integrator, contact=contact, ground=ground)
    X, F = rollout(step, np.concatenate([q0, v0]), u, compiled=compiled)
    X = np.vstack([np.concatenate([q0, v0]), X])
    art = articulation(model)
    names = tuple(c.name for c in art.contacts) if used_ground is not None else ()
    if names:
        last = np.array(fn.ground_force_function(art, used_ground)(X[-1, : model.nq], X[-1, model.nq:])).T[None]
        F = np.concatenate([F, last])
    else:
        F = np.zeros((n + 1, 0, 3))
    return Trajectory(np.arange(n + 1) * dt, X[:, : model.nq], X[:, model.nq:], np.array(u), F, names)

"""Closed-loop simulation: controllers and plant compiled into one step, rolled out in C.

The loop's state is z = [q; v; s] (s: every controller's state, one after the other). Each
step takes w = [t; r at each integrator stage; p]: the reference signals sampled where the
integrator evaluates them (RK4: t, t + dt/2, t + dt; semi-implicit Euler: t), then the
parameters, so a rollout may change parameters from step to step (a script of commands) and a
moved target changes numbers, never the compiled code. Controllers are evaluated at every
stage, so the loop integrates the continuous closed-loop dynamics (RK4: fourth order).

Every step also outputs y: the applied actuator torques (gear * clipped control) and the
signals registered with `output` (tracking errors, a centre of mass), at the step's start.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal

import casadi as ca
import numpy as np

from physanim.control.controller import Controller, Parameter
from physanim.control.objectives import Layout
from physanim.control.plant import Plant
from physanim.control.pool import RolloutProblem, run_chunks
from physanim.dynamics import functions as fn
from physanim.dynamics.compile import compile_function

IntegratorName = Literal["euler", "rk4"]
STAGES = {"euler": (0.0,), "rk4": (0.0, 0.5, 1.0)}


@dataclass
class Signals:
    """What a controller's inputs may be wired to, at one evaluation (symbols)."""

    t: ca.SX
    q: ca.SX
    v: ca.SX
    plant: Plant
    references: dict[str, tuple[ca.SX, ca.SX, ca.SX]]  # name -> (value, rate, acceleration)
    params: dict[str, ca.SX]
    outputs: dict[str, ca.SX] = field(default_factory=dict)  # controller name -> its output here


@dataclass(frozen=True)
class ToActuators:
    """Output k drives actuator indices[k] (its control: output / gear, then clipped by the plant)."""

    indices: tuple[int, ...]


@dataclass(frozen=True)
class ToDofs:
    """Output k is a generalized force added at velocity index dofs[k] (no actuator, no limit)."""

    dofs: tuple[int, ...]


@dataclass
class _Bound:
    name: str
    controller: Controller
    inputs: Callable[[Signals], dict[str, ca.SX]]
    output: ToActuators | ToDofs | None  # None: the output is only read by other controllers
    state: slice = field(default_factory=lambda: slice(0, 0))


class LoopBuilder:
    """Wire controllers to a plant; `build` compiles the closed-loop step."""

    def __init__(self, plant: Plant):
        self.plant = plant
        self.bound: list[_Bound] = []
        self.parameters: list[Parameter] = list(plant.parameters())
        self.references: dict[str, int] = {}
        self.outputs: dict[str, tuple[int, Callable[[Signals], ca.SX]]] = {}

    def reference(self, name: str, size: int) -> None:
        """A reference signal of `size` entries (value, rate and acceleration given per stage)."""
        self.references[name] = size

    def add(self, name: str, controller: Controller, *, inputs: Callable[[Signals], dict[str, ca.SX]],
            output: ToActuators | ToDofs | None) -> None:
        n_out = controller.output[1]
        if output is not None and len(getattr(output, "indices", getattr(output, "dofs", ()))) != n_out:
            raise ValueError(f"controller '{name}' has {n_out} outputs; wire each to one actuator or DOF")
        self.bound.append(_Bound(name, controller, inputs, output))
        self.parameters += [Parameter(f"{name}.{p.name}", p.size, p.default, p.lower, p.upper, p.units, p.doc)
                            for p in controller.parameters]

    def output(self, name: str, size: int, signal: Callable[[Signals], ca.SX]) -> None:
        """Record a signal at every step (e.g. a tracking error)."""
        self.outputs[name] = (size, signal)

    def build(self, *, dt: float, integrator: IntegratorName = "rk4", compiled: bool = True) -> ClosedLoop:
        return ClosedLoop(self, dt=dt, integrator=integrator, compiled=compiled)


def _slices(sizes: Mapping[str, int], start: int = 0) -> dict[str, slice]:
    out = {}
    for name, size in sizes.items():
        out[name] = slice(start, start + size)
        start += size
    return out


class ClosedLoop:
    """The compiled loop: step (z, w) -> (z_next, y), rollout over many steps, layouts of z, w, y."""

    CHUNK = 250

    def __init__(self, b: LoopBuilder, *, dt: float, integrator: IntegratorName, compiled: bool):
        self.plant, self.dt, self.integrator = b.plant, float(dt), integrator
        model = b.plant.model
        self.nq, self.nv, self.nu = model.nq, model.nv, model.nu
        start = self.nq + self.nv
        for bound in b.bound:
            bound.state = slice(start, start + bound.controller.state_size)
            start += bound.controller.state_size
        self.nz = start
        self.bound = b.bound
        self.parameters = {p.name: p for p in b.parameters}
        self.p_slices = _slices({p.name: p.size for p in b.parameters})
        self.np = sum(p.size for p in b.parameters)
        self.r_slices = _slices({n: 3 * s for n, s in b.references.items()})
        self.nr = 3 * sum(b.references.values())
        self.y_slices = _slices({"torque": self.nu, **{n: s for n, (s, _) in b.outputs.items()}})
        self.ny = self.nu + sum(s for s, _ in b.outputs.values())
        self.stages = STAGES[integrator]
        self.nw = 1 + len(self.stages) * self.nr + self.np
        self._derivative = self._build_derivative(b)
        self.step = self._build_step()
        self.chunk_symbolic = self.step.mapaccum("closed_loop", self.CHUNK)
        self.chunk = compile_function(self.chunk_symbolic) if compiled else self.chunk_symbolic

    # -- construction
    def _build_derivative(self, b: LoopBuilder) -> ca.Function:
        t, r, p = ca.SX.sym("t"), ca.SX.sym("r", self.nr), ca.SX.sym("p", self.np)
        # q and v are symbols of their own (not slices of z): point velocities differentiate along them
        q, v = ca.SX.sym("q", self.nq), ca.SX.sym("v", self.nv)
        z = ca.vertcat(q, v, ca.SX.sym("s", self.nz - self.nq - self.nv))
        params = {n: p[view] for n, view in self.p_slices.items()}
        refs = {}
        for n, view in self.r_slices.items():
            size = (view.stop - view.start) // 3
            block = r[view]
            refs[n] = (block[:size], block[size:2 * size], block[2 * size:])
        sig = Signals(t, q, v, self.plant, refs, params)
        u, tau = ca.SX.zeros(self.nu), ca.SX.zeros(self.nv)
        rates = []
        gears = {d: drive.gear for d, drive in enumerate(self.plant.art.drives)}
        for bound in self.bound:
            c = bound.controller
            cp = ca.vertcat(*[params[f"{bound.name}.{x.name}"] for x in c.parameters]) if c.parameters else ca.SX(0, 1)
            out, rate = c(t, z[bound.state], bound.inputs(sig), cp)
            sig.outputs[bound.name] = out
            rates.append(rate)
            if isinstance(bound.output, ToActuators):
                for k, index in enumerate(bound.output.indices):
                    u[index] += out[k] / gears[index]
            elif isinstance(bound.output, ToDofs):
                for k, dof in enumerate(bound.output.dofs):
                    tau[dof] += out[k]
        a = self.plant.accelerations(q, v, u, tau, params)
        applied = ca.vertcat(*[dr.gear * ca.fmin(ca.fmax(u[k], dr.lower), dr.upper)
                               for k, dr in enumerate(self.plant.art.drives)]) if self.nu else ca.SX(0, 1)
        y = ca.vertcat(applied, *[signal(sig) for _, signal in b.outputs.values()])
        s_rate = ca.vertcat(*rates) if rates else ca.SX(0, 1)
        return ca.Function("closed_loop_rates", [t, z, r, p], [a, s_rate, y], ["t", "z", "r", "p"],
                           ["a", "state_rate", "y"], {"cse": True})

    def _build_step(self) -> ca.Function:
        sym = ca.SX if self.integrator == "euler" else ca.MX
        z, w = sym.sym("z", self.nz), sym.sym("w", self.nw)
        t, p = w[0], w[self.nw - self.np:]
        rs = [w[1 + k * self.nr:1 + (k + 1) * self.nr] for k in range(len(self.stages))]
        art, dt, nq, nv = self.plant.art, self.dt, self.nq, self.nv
        rate_q, normalize = fn.configuration_rate_function(art), fn.normalize_function(art)
        f = self._derivative

        def split(x):  # noqa: ANN001, ANN202
            return x[:nq], x[nq:nq + nv], x[nq + nv:]

        q, v, s = split(z)
        a1, sr1, y = f(t, z, rs[0], p)
        if self.integrator == "euler":
            v1 = v + dt * a1
            z1 = ca.vertcat(normalize(q + dt * rate_q(q, v1)), v1, s + dt * sr1)
        else:
            def rate(x, a, sr):  # noqa: ANN001, ANN202
                return ca.vertcat(rate_q(x[:nq], x[nq:nq + nv]), a, sr)

            k1 = rate(z, a1, sr1)
            x2 = z + dt / 2 * k1
            a2, sr2, _ = f(t + dt / 2, x2, rs[1], p)
            k2 = rate(x2, a2, sr2)
            x3 = z + dt / 2 * k2
            a3, sr3, _ = f(t + dt / 2, x3, rs[1], p)
            k3 = rate(x3, a3, sr3)
            x4 = z + dt * k3
            a4, sr4, _ = f(t + dt, x4, rs[2], p)
            k4 = rate(x4, a4, sr4)
            z1 = z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            z1 = ca.vertcat(normalize(z1[:nq]), z1[nq:])
        return ca.Function("closed_loop_step", [z, w], [z1, y], ["z", "w"], ["z_next", "y"])

    # -- use
    def initial_state(self, q0: np.ndarray, v0: np.ndarray) -> np.ndarray:
        s0 = [bound.controller.state0() for bound in self.bound]
        return np.concatenate([q0, v0, *s0])

    def parameter_vector(self, values: Mapping[str, float | list[float] | np.ndarray] | None = None) -> np.ndarray:
        values = dict(values or {})
        unknown = set(values) - set(self.parameters)
        if unknown:
            raise KeyError(f"the closed loop has no parameter(s) {sorted(unknown)}; it has {sorted(self.parameters)}")
        return np.concatenate([self.parameters[n].value(values.get(n)) for n in self.p_slices]) if self.np \
            else np.zeros(0)

    def inputs(self, n_steps: int, references: Mapping[str, Callable[[np.ndarray], tuple]] | None = None,
               params: np.ndarray | None = None, *, start: float = 0.0) -> np.ndarray:
        """W (n_steps, nw): step times (from `start`), references sampled at the stages, parameters (one row,
        or one per step)."""
        W = np.zeros((n_steps, self.nw))
        t = start + np.arange(n_steps) * self.dt
        W[:, 0] = t
        for k, c in enumerate(self.stages):
            for name, s in self.r_slices.items():
                value, rate, accel = references[name](t + c * self.dt)  # type: ignore[index]
                base = 1 + k * self.nr
                W[:, base + s.start:base + s.stop] = np.hstack([value, rate, accel])
        if self.np:
            W[:, self.nw - self.np:] = self.parameter_vector() if params is None else params
        return W

    def rollout(self, z0: np.ndarray, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States after each step (N, nz) and outputs at the start of each step (N, ny)."""
        return run_chunks(self.chunk, z0, W, self.nz, self.ny, self.CHUNK)

    def output_at(self, t: float, z: np.ndarray, w: np.ndarray) -> np.ndarray:
        """y at one state (e.g. the last one, which no step starts from)."""
        r = w[1:1 + self.nr]
        return np.array(self._derivative(t, z, r, w[self.nw - self.np:])[2]).ravel()

    def y_layout(self) -> dict[str, tuple[int, int]]:
        return {n: (s.start, s.stop) for n, s in self.y_slices.items()}

    def problem(self, z0: np.ndarray, W: np.ndarray, tuned: list[int], terms: list, layout: Layout) -> RolloutProblem:
        """What a pool worker needs to roll this loop out for candidates of the parameter entries `tuned`."""
        columns = np.asarray(tuned, dtype=int) + (self.nw - self.np)
        return RolloutProblem(function=self.chunk_symbolic.serialize(), chunk=self.CHUNK, nz=self.nz, ny=self.ny,
                              z0=np.asarray(z0, dtype=float), W=W, columns=columns, terms=list(terms), layout=layout)

"""Initial guesses: a motion given as samples of q (and optionally u) in time, packed into x0.

A guess is interpolated with a shape-preserving cubic (PCHIP), whose derivatives give the
velocities and accelerations a collocation scheme needs. Contact forces start as the weight
shared among the points that push, torques at zero unless given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from physanim.dynamics.figure import Figure
from physanim.spacetime.problem import Problem
from physanim.spacetime.transcription.base import edges_per_point
from physanim.spacetime.transcription.manifold import aligned


@dataclass
class Guess:
    """q (N, nq) at strictly increasing times (N,), s; u (N, nu) optional; phase durations optional."""

    times: np.ndarray
    q: np.ndarray
    u: np.ndarray | None = None
    durations: list[float] | None = None

    def curves(self) -> tuple[PchipInterpolator, PchipInterpolator | None]:
        qf = PchipInterpolator(np.asarray(self.times, float), np.asarray(self.q, float), axis=0, extrapolate=True)
        uf = None if self.u is None else PchipInterpolator(np.asarray(self.times, float), np.asarray(self.u, float),
                                                           axis=0, extrapolate=True)
        return qf, uf


def default_guess(problem: Problem) -> Guess:
    """Straight lines in time between the values that pose constraints give (else zero, or held)."""
    terms_coords = problem.model.coordinate_names()
    starts = problem.nominal_times()
    given: dict[str, list[tuple[float, float]]] = {c: [] for c in terms_coords}
    for c in problem.constraints:
        if c.type == "pose":
            ref = problem.resolve(c.at)
            p = problem.phases[ref.phase]
            t = starts[ref.phase] + p.nominal_duration() * ref.knot / p.steps
            for name, value in c.q.items():
                given[name].append((t, value))
    times = np.linspace(0.0, starts[-1], 64)
    q = np.zeros((times.size, len(terms_coords)))
    for j, name in enumerate(terms_coords):
        points = sorted(given[name])
        if points:
            q[:, j] = np.interp(times, [p[0] for p in points], [p[1] for p in points])
    for i in problem.model.quaternion_starts():  # a rotation: the shorter arc between the poses (its
        keys: dict[float, np.ndarray] = {}  # components interpolated between sign-aligned keys, normalized)
        for name_k, name in enumerate(terms_coords[i:i + 4]):
            for t, value in given[name]:
                keys.setdefault(t, np.zeros(4))[name_k] = value
        if not keys:
            q[:, i] = 1.0
            continue
        at = sorted(keys)
        rotations = aligned(np.array([keys[t] for t in at]), [0])
        for k in range(4):
            q[:, i + k] = np.interp(times, at, rotations[:, k])
    return Guess(times, aligned(q, problem.model.quaternion_starts()))


def _configurations(figure: Figure, qf: PchipInterpolator, t: np.ndarray) -> np.ndarray:
    """The guess's q at these times (N, nq), each quaternion of unit length and near the one before."""
    return aligned(qf(t), figure.quaternion_slices)


def _velocities(figure: Figure, qf: PchipInterpolator, t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """v and a (N, nv) of the guess: its coordinate rates, turned into body angular velocities where q
    has quaternions (and a free joint's velocity into its body frame)."""
    qd, qdd = qf.derivative(1)(t), qf.derivative(2)(t)
    if figure.nq == figure.nv:
        return qd, qdd
    v, a = figure.rates_to_velocities_function().map(t.size)(q.T, qd.T, qdd.T)
    return np.asarray(v).T, np.asarray(a).T


def durations_of(problem: Problem, guess: Guess) -> np.ndarray:
    d = np.array(guess.durations if guess.durations is not None else [p.nominal_duration() for p in problem.phases])
    lower, upper = np.array([p.bounds() for p in problem.phases]).T
    return np.clip(d, lower, upper)


def forces_guess(figure: Figure, points: list[str]) -> np.ndarray:
    """Cone-edge weights of the contact forces: the weight shared among the pushing points, straight up."""
    if not points:
        return np.zeros(0)
    k = edges_per_point(figure)
    weight = figure.total_mass * float(np.linalg.norm(np.asarray(figure.model.gravity)))
    return np.full(k * len(points), weight / len(points) / k)


def pack_finite_differences(var, figure: Figure, problem: Problem, refs: list[tuple[int, int]],  # noqa: ANN001
                            pushing: list[list[str]], guess: Guess) -> np.ndarray:
    d = durations_of(problem, guess)
    starts = np.concatenate([[0.0], np.cumsum(d)])
    t = np.array([starts[i] + d[i] * k / problem.phases[i].steps for i, k in refs])
    h0, h1 = d[0] / problem.phases[0].steps, d[-1] / problem.phases[-1].steps
    qf, uf = guess.curves()
    x0 = np.zeros(var.size)
    x0[var.slices["duration"]] = d[[p.free for p in problem.phases]]
    x0[var.index("q")] = _configurations(figure, qf, np.concatenate([[t[0] - h0], t, [t[-1] + h1]])).T
    if uf is not None:
        x0[var.index("u")] = uf(t).T
    x0[var.slices["contact_force"]] = np.concatenate([forces_guess(figure, c) for c in pushing] or [np.zeros(0)])
    return x0


def pack_hermite_simpson(var, figure: Figure, problem: Problem, pushing: list[list[str]],  # noqa: ANN001
                         guess: Guess) -> np.ndarray:
    d = durations_of(problem, guess)
    starts = np.concatenate([[0.0], np.cumsum(d)])
    t = np.concatenate([starts[i] + d[i] * np.arange(2 * p.steps + 1) / (2 * p.steps)
                        for i, p in enumerate(problem.phases)])
    qf, uf = guess.curves()
    x0 = np.zeros(var.size)
    x0[var.slices["duration"]] = d[[p.free for p in problem.phases]]
    q = _configurations(figure, qf, t)
    v, a = _velocities(figure, qf, t, q)
    x0[var.index("q")], x0[var.index("v")], x0[var.index("a")] = q.T, v.T, a.T
    if uf is not None:
        x0[var.index("u")] = uf(t).T
    x0[var.slices["contact_force"]] = np.concatenate([forces_guess(figure, c) for c in pushing] or [np.zeros(0)])
    return x0

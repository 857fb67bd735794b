"""How physical a motion is, measured against the continuous dynamics.

- energy_validity: the energy drift of a passive figure, or the error of the energy balance
  E(t) - E(0) = the work of the actuators and dampers;
- resimulation_defect: each sample's state carried by forward dynamics over its interval to the
  next sample, under the motion's own generalized forces; the largest gap to that next sample.
  Local, so an unstable motion (a figure balancing) does not make it grow the way one open-loop
  re-simulation of the whole would.
- starting_depth: how far a figure starts inside the floor (its lowest contact point at q0);
- blown_up: a ground force beyond BLOW_UP_WEIGHTS times the figure's weight, said in words. Hops,
  landings, drops and gaits of the built-ins stay under 5 times (the biped dropped at 10 m/s: 28); a
  biped started 1 m inside the floor took 94 times (49 000 N) and flew 40 m up.
"""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np

from physanim import cache
from physanim.dynamics.compile import compile_function
from physanim.dynamics.figure import Figure
from physanim.models.schema import GroundContact
from physanim.progress import Progress, ReportFn, StopFn
from physanim.simulation.plant import ArticulatedPlant
from physanim.simulation.steps import hybrid_step

BLOW_UP_WEIGHTS = 50.0  # a contact force beyond this many times the figure's weight: the simulation blew up
INSIDE_FLOOR_M = 0.01  # a start deeper than this below the floor is refused (a settled stance sinks ~5 mm)
RESIMULATION_SUBSTEPS = 4  # RK4 steps per sample interval when a Motion is re-simulated
RESIMULATION_BLOCK = 1024  # sample intervals per evaluation


def energy_validity(figure: Figure, q: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float) -> dict[str, float]:
    """Energy drift of a passive figure or, with actuators or dampers at work, the error of the energy
    balance E(t) - E(0) = their work (trapezoidal rule on the steps); for motions without ground contact.

    tau (n, nv): the actuators' generalized forces held over each step. Relative figures divide by the
    largest kinetic energy, potential-energy change or work along the motion.
    """
    kinetic, potential = (np.array(e).ravel() for e in figure.energy_function().map(len(q))(q.T, v.T))
    energy = kinetic + potential
    damping = np.array(figure.articulation.damping)
    work = _work(figure, v, tau, dt)
    error = float(np.max(np.abs(energy - energy[0] - work)))
    scale = max(float(kinetic.max()), float(np.ptp(potential)), float(np.abs(work).max()), 1e-12)
    name = "energy_drift" if not np.any(tau) and not np.any(damping) else "energy_balance_error"
    return {f"{name}_J": error, f"{name}_relative": error / scale}


def contact_energy_validity(figure: Figure, q: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float,
                            ground: GroundContact) -> dict[str, float]:
    """Energy the figure gained beyond the work put in, on the spring-damper ground: the largest
    [E(t) + S(t)] - [E(0) + S(0)] - W(t) along the motion, where S is the energy in the ground's springs
    (k depth^2 / 2 per point in the floor) and W the work of the actuators and joint dampers (trapezoidal
    rule). The ground's damping and friction only take energy, and its push is never a pull (a pulling
    spring-damper force is cut to 0 while the point leaves, when k depth d(depth)/dt < 0): so this is at most 0
    in the continuous dynamics, and what is above 0 is the integrator's gain. A blown-up simulation gains
    without bound; relative: divided by a scale the start and the work set (the larger of the starting kinetic
    energy, the figure's weight lifted 1 m and the most work put in), not by the motion's own extremes, which a
    blow-up inflates with its gain."""
    with np.errstate(over="ignore", invalid="ignore"):  # a blown-up run overflows: its gain is then infinite
        kinetic, potential = (np.array(e).ravel() for e in figure.energy_function().map(len(q))(q.T, v.T))
        heights = np.array(figure.contact_function().map(len(q))(q.T, v.T)[0])[1].reshape(len(figure.contacts), -1)
        springs = 0.5 * ground.stiffness * (np.maximum(-heights, 0.0) ** 2).sum(axis=0)
        work = _work(figure, v, tau, dt)
        total = kinetic + potential + springs
        excess = total - total[0] - work
    # past the range of a float (a blown-up run): the largest float, which a Motion can carry (inf it cannot)
    gain = float(max(0.0, np.max(excess))) if np.all(np.isfinite(excess)) else sys.float_info.max
    weight = figure.total_mass * float(np.linalg.norm(figure.model.gravity))
    with np.errstate(over="ignore", invalid="ignore"):
        put_in = np.abs(np.cumsum(dt * (tau * 0.5 * (v[1:] + v[:-1])).sum(axis=1)))  # the actuators' work alone
    put_in = put_in[np.isfinite(put_in)]
    scale = max(float(kinetic[0]), weight * 1.0, float(put_in.max()) if put_in.size else 0.0, 1e-12)
    return {"energy_gain_beyond_work_J": gain, "energy_gain_beyond_work_relative": gain / scale}


def _work(figure: Figure, v: np.ndarray, tau: np.ndarray, dt: float) -> np.ndarray:
    """The work of the actuators (tau held over each step) and the joint dampers up to each sample (trapezoidal)."""
    damping = np.array(figure.articulation.damping)
    power_damping = -0.5 * (damping * v[1:] ** 2 + damping * v[:-1] ** 2).sum(axis=1)
    return np.r_[0.0, np.cumsum(dt * ((tau * 0.5 * (v[1:] + v[:-1])).sum(axis=1) + power_damping))]


def max_penetration(figure: Figure, q: np.ndarray) -> float:
    """How deep the lowest contact point goes below the ground (m) over the samples q (N, nq); 0 above it."""
    heights = np.array(figure.contact_function().map(len(q))(q.T, np.zeros((figure.nv, len(q))))[0])[1]
    return float(max(0.0, -heights.min())) if heights.size else 0.0


def starting_depth(figure: Figure, q0: np.ndarray) -> tuple[float, str]:
    """How deep (m, positive below y = 0) the lowest contact point is at q0, and its name ((0, "") without
    contact points)."""
    if not figure.contacts:
        return 0.0, ""
    heights = np.array(figure.contact_function()(np.asarray(q0, dtype=float), np.zeros(figure.nv))[0])[1]
    k = int(np.argmin(heights))
    return float(-heights[k]), figure.contacts[k]


def inside_floor(figure: Figure, q0: np.ndarray) -> str | None:
    """Words for a start deeper than INSIDE_FLOOR_M inside the floor (with the height that would put the
    figure on it, when its root moves up and down), or None."""
    depth, point = starting_depth(figure, q0)
    if depth <= INSIDE_FLOOR_M:
        return None
    said = f"the figure starts inside the floor: its contact point '{point}' is {depth:.3f} m below y = 0"
    names = list(figure.coordinates)
    root = next((n for n in names if n.endswith("_y")), None)
    if root is not None and figure.model.bodies[0].joint.type in ("planar", "free"):
        said += f"; raise it, for example {root} = {float(q0[names.index(root)]) + depth + 0.001:.3f}"
    return said


def blown_up(figure: Figure, names: tuple[str, ...] | list[str], forces: np.ndarray, dt: float) -> str | None:
    """Words for a blow-up, or None: forces (n, n_contacts, 3) are the ground's on each point, step by step."""
    if not len(names) or not forces.size:
        return None
    weight = figure.total_mass * float(np.linalg.norm(figure.model.gravity))
    if weight <= 0:
        return None
    magnitude = np.linalg.norm(forces, axis=2)
    step, point = np.unravel_index(int(np.argmax(magnitude)), magnitude.shape)
    peak = float(magnitude[step, point])
    if peak <= BLOW_UP_WEIGHTS * weight:
        return None
    return (f"the simulation blew up: the ground pushed {peak:.0f} N on '{names[point]}' at t = {step * dt:.3f} s, "
            f"{peak / weight:.0f} times the figure's weight ({weight:.0f} N; beyond {BLOW_UP_WEIGHTS:.0f} times a run "
            "is taken as blown up): the figure may have started inside the floor, the step may be too long for the "
            "ground's stiffness, or it crashed harder than any figure survives")


def _window(plant: ArticulatedPlant) -> ca.Function:
    """RESIMULATION_SUBSTEPS RK4 steps under raw generalized forces, compiled once per plant."""
    def build() -> ca.Function:
        step = hybrid_step(plant, (False,) * plant.nv, integrator="rk4").function
        return compile_function(step.mapaccum("window", RESIMULATION_SUBSTEPS))

    return cache.memo("simulation.windows", plant.key, build)


def resimulation_defect(figure: Figure, ground: GroundContact | None, times: np.ndarray, x: np.ndarray,
                        tau: np.ndarray, *, report: ReportFn, should_stop: StopFn) -> float | None:
    """Forward dynamics from each sample's state (x = [q; v]) over its interval to the next sample, under
    the generalized forces tau (N, nv) interpolated linearly between samples (and the ground, when given):
    max |q_end - q_next| over the intervals. None when stopped."""
    nq, nv, m = figure.nq, figure.nv, RESIMULATION_SUBSTEPS
    window = _window(ArticulatedPlant(figure, ground))
    worst = 0.0
    for start in range(0, len(times) - 1, RESIMULATION_BLOCK):
        if should_stop():
            return None
        k = np.arange(start, min(len(times) - 1, start + RESIMULATION_BLOCK))
        h = (times[k + 1] - times[k]) / m
        s = (np.arange(m) + 0.5) / m  # midpoints of the substeps, as fractions of the interval
        forces = tau[k, None, :] * (1 - s)[None, :, None] + tau[k + 1, None, :] * s[None, :, None]
        u = np.concatenate([np.repeat(h, m)[:, None], forces.reshape(-1, nv)], axis=1)
        states = np.array(window.map(len(k))(x[k].T, u.T)[0])[:, m - 1::m].T
        block = float(np.max(np.abs(states[:, :nq] - x[k + 1, :nq])))
        if not np.isfinite(block):
            return float("inf")
        worst = max(worst, block)
        report(Progress(iteration=int(k[-1]) + 1, message=f"re-simulation: interval {k[-1] + 1} of {len(times) - 1}"))
    return worst

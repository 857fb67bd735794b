"""Constraints and objectives written once over nodes, whatever the transcription.

- the equations of motion at every node: inverse_dynamics(q, v, a, f_contact) = B u (the model's
  passive joint forces included), so no mass matrix is inverted and contact forces enter as
  external forces on the bodies;
- the declared constraints at their events (pose, point, centre of mass, periodicity) or over
  the interval (ground clearance, obstacle);
- the weighted objective.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca

from physanim.dynamics.figure import Figure
from physanim.spacetime.constraints import AXES
from physanim.spacetime.problem import NodeRef, Problem, torque_limits
from physanim.spacetime.terms import actuator_velocity, contact_wrench
from physanim.spacetime.transcription.base import Elastic, Node, Parameters, Rows
from physanim.spacetime.transcription.manifold import Manifold, conj, qmul, unit

INF = float("inf")


InverseDynamics = Callable[[ca.SX, ca.SX, ca.SX, ca.SX], ca.SX]


def inverse_dynamics(figure: Figure, problem: Problem, params: Parameters) -> InverseDynamics:
    """(q, v, a, contact wrench) -> generalized forces of the figure with its `mass_scales` applied: the given
    model's inverse dynamics plus (s - 1) times each scaled body's share (inverse dynamics is linear in the
    inertias), the factors read from the parameters, so another factor is a warm re-solve, not a new solver."""
    full = figure.inverse_dynamics_function()
    scales = params["mass_scales"]
    shares = [(scales[k], figure.body_inverse_dynamics_function(body))
              for k, body in enumerate(sorted(problem.mass_scales))]

    def tau(q: ca.SX, v: ca.SX, a: ca.SX, wrench: ca.SX) -> ca.SX:
        out = full(q, v, a, wrench)
        for s, share in shares:
            out = out + (s - 1) * share(q, v, a)
        return out

    return tau


def add_dynamics(rows: Rows, figure: Figure, nodes: list[Node], inverse: InverseDynamics) -> None:
    for k, n in enumerate(nodes):
        if n.a is None:
            continue
        wrench = contact_wrench(figure, n.q, n.forces) if n.forces else ca.SX.zeros(6, len(figure.bodies))
        residual = inverse(n.q, n.v, n.a, wrench) - ca.mtimes(figure.actuation, n.u)
        rows.add("dynamics", residual, node=k, labels=figure.velocities)


def add_junction(rows: Rows, figure: Figure, nodes: list[Node], column: int, impulse: dict[str, ca.SX] | None,
                 inverse: InverseDynamics) -> None:
    """Node `column` starts a phase at the instant node `column - 1` ended the last one: q continuous;
    v continuous, or after an inelastic impact at touchdown M (v+ - v-) = J' impulse."""
    before, after = nodes[column - 1], nodes[column]
    manifold = Manifold.of(figure)
    if manifold.curved:  # a rotation's three rows (its quaternion's four would repeat the norm's gauge row)
        rows.add("continuity", manifold.difference(before.q, after.q), node=column, labels=manifold.tangent_names)
    else:
        rows.add("continuity", after.q - before.q, node=column, labels=figure.coordinates)
    if impulse is None:
        rows.add("continuity", after.v - before.v, node=column, labels=[n + "'" for n in figure.velocities])
        return
    zero = ca.SX.zeros(figure.nv)
    rows.add("impact", inverse(after.q, zero, after.v - before.v, contact_wrench(figure, after.q, impulse))
             - inverse(after.q, zero, zero, ca.SX.zeros(6, len(figure.bodies))), node=column, labels=figure.velocities)


def add_declared(rows: Rows, figure: Figure, problem: Problem, params: Parameters, nodes: list[Node],
                 event_node: dict[NodeRef, int], elastic: Elastic) -> None:
    """The declared constraints, each taking its values from its named parameter block."""
    manifold = Manifold.of(figure)
    quaternions = set(manifold.quaternion_indices)
    for index, c in enumerate(problem.constraints):
        values = params[f"constraints.{index}"]
        name = c.label()
        at = getattr(c, "at", None)
        k = event_node[problem.resolve(at)] if at is not None else None
        n = nodes[k] if k is not None else None

        def equal(expr: ca.SX, label: str, c=c, name=name, k=k) -> None:  # noqa: ANN001 (c bound per loop)
            slack = elastic.equality(name, label, k) if getattr(c, "elastic", False) else 0
            rows.add(name, expr + slack, node=k, labels=[label])

        if c.type == "pose":
            given = {coord: values[j] for j, coord in enumerate(sorted(c.q))}
            for coord in sorted(c.q):
                if figure.coordinates.index(coord) not in quaternions:
                    equal(n.q[figure.coordinates.index(coord)] - given[coord], coord)
            for iq, _ in manifold.rotations:  # a rotation: the vector part of target* q, zero for q and -q
                names = figure.coordinates[iq: iq + 4]
                if names[0] in given:
                    target = unit(ca.vertcat(*[given[m] for m in names]))
                    error = qmul(conj(target), n.q[iq: iq + 4])[1:4]
                    for axis in range(3):
                        equal(error[axis], names[0].removesuffix("_qw") + " r" + "xyz"[axis])
            for j, vel in enumerate(sorted(c.v), start=len(c.q)):
                equal(n.event_velocity[figure.velocities.index(vel)] - values[j], vel + "'")
        elif c.type in ("point", "com"):
            f = figure.com_function() if c.type == "com" else figure.point_function(c.body, c.point)
            position, velocity = f(n.q, n.event_velocity)
            j = 0
            for axis in sorted(c.position):
                equal(position[AXES[axis]] - values[j], axis)
                j += 1
            for axis in sorted(c.velocity):
                equal(velocity[AXES[axis]] - values[j], axis + "'")
                j += 1
        elif c.type == "torque_limits" and c.elastic:
            limits = sorted(torque_limits(problem, c))
            for k2, n2 in enumerate(nodes):
                if n2.u is None:
                    continue
                for j, actuator in enumerate(limits):
                    u = n2.u[figure.actuators.index(actuator)]
                    s = elastic.slack(name, actuator, k2, 2)
                    rows.add(name, ca.vertcat(values[2 * j + 1] - u + s[0], u - values[2 * j] + s[1]), 0.0, INF,
                             node=k2, labels=[actuator] * 2)
        elif c.type in ("ground_clearance", "obstacle"):
            for k2, n2 in enumerate(nodes):
                if n2.a is None:
                    continue
                position = figure.contact_function()(n2.q, ca.SX.zeros(figure.nv))[0]
                points = [(pt, position[:, figure.contacts.index(pt)]) for pt in c.points if pt not in n2.pinned]
                points += [(b.label(), figure.point_function(b.body, b.point)(n2.q, n2.v)[0]) for b in c.bodies]
                for label, p in points:
                    if c.type == "ground_clearance":
                        rows.add(name, p[1] - values[0], 0.0, INF, node=k2, labels=[label])
                    else:
                        x0, x1, height, eps = (values[i] for i in range(4))
                        bump = 1 / (1 + ca.exp((x0 - p[0]) / eps)) / (1 + ca.exp((p[0] - x1) / eps))
                        rows.add(name, p[1] - height * bump, 0.0, INF, node=k2, labels=[label])
        elif c.type == "velocity_limits":
            for k2, n2 in enumerate(nodes):
                if n2.a is None:
                    continue
                for j, name_v in enumerate(sorted(c.limits)):
                    v = n2.v[figure.velocities.index(name_v)]
                    rows.add(name, ca.vertcat(values[j] - v, values[j] + v), 0.0, INF, node=k2, labels=[name_v] * 2)
        elif c.type == "periodic":
            first, last = nodes[event_node[problem.resolve("start")]], nodes[event_node[problem.resolve("end")]]
            for j, coord in enumerate(c.coordinates):
                i = figure.coordinates.index(coord)
                if i not in quaternions:
                    rows.add(name, last.q[i] - first.q[i] - values[j], labels=[coord])
            for iq, _ in manifold.rotations:  # a rotation ends as it started (no offsets: check_problem)
                if figure.coordinates[iq] in c.coordinates:
                    joint = figure.coordinates[iq].removesuffix("_qw")
                    rows.add(name, qmul(conj(first.q[iq: iq + 4]), last.q[iq: iq + 4])[1:4],
                             labels=[f"{joint} r{a}" for a in "xyz"])
            if c.velocities:
                for i in manifold.velocity_indices([figure.coordinates.index(coord) for coord in c.coordinates]):
                    rows.add(name, last.event_velocity[i] - first.event_velocity[i],
                             labels=[figure.velocities[i] + "'"])
        # joint_limits and torque_limits are bounds on the variables (see bounds.py)


def objective(problem: Problem, figure: Figure, weights: ca.SX, nodes: list[Node], durations: ca.SX,
              elastic: Elastic, elastic_weight: ca.SX, *, piecewise_linear: bool = False) -> ca.SX:
    """The weighted sum of the declared terms (weights: their parameters, in order), and the elastic penalty.

    Integrals of squares use each node's quadrature weight; with `piecewise_linear`, the exact integral
    of the square of the quantity's linear interpolant between consecutive nodes, h/3 (z0^2 + z0 z1 + z1^2)
    per interval: a scheme whose torques may alternate from node to node (one spline span per interval)
    would otherwise find Simpson's weights (1, 4, 2, 4, ...) cheaper than the motion's true cost."""
    timed = [n for n in nodes if n.u is not None]

    def integral(z: Callable[[Node], ca.SX]) -> ca.SX:
        if not piecewise_linear:
            return sum(n.weight * ca.sumsqr(z(n)) for n in timed)
        total = ca.SX(0)
        for a, b in zip(timed, timed[1:], strict=False):
            if not b.same_time_as_previous:
                za, zb = z(a), z(b)
                total += (b.t - a.t) / 3 * (ca.sumsqr(za) + ca.dot(za, zb) + ca.sumsqr(zb))
        return total

    def contact(n: Node) -> ca.SX:
        return ca.vertcat(*[n.forces.get(c, ca.SX.zeros(3)) for c in figure.contacts]) if figure.contacts \
            else ca.SX(0, 1)

    total = ca.SX(0)
    for w, term in zip(ca.vertsplit(weights), problem.objectives, strict=True):
        if term.type == "torque_squared":
            value = integral(lambda n: n.u)
        elif term.type == "mechanical_power":
            value = integral(lambda n: n.u * actuator_velocity(figure, n.v))
        elif term.type == "contact_force_squared":
            value = integral(contact)
        elif term.type == "torque_smoothness":
            value = ca.SX(0)
            for a, b in zip(timed, timed[1:], strict=False):
                if not b.same_time_as_previous:
                    value += ca.sumsqr(b.u - a.u) / (b.t - a.t)
        else:  # duration
            value = ca.sum1(durations)
        total += w * value
    return total + elastic_weight * elastic.cost()

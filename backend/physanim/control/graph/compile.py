"""A control graph compiled with the dynamics into ONE simulation Step, (z, p) -> (z_next, y).

z = [q; v; state index; time in state (s); t (s); memories], p = the graph's flat parameter vector (see
`parameter_table`), y = [actuator controls; ground force on each contact point, 3 each]. In one
step: the sensors are read at the start; the active state's transitions are tried in order and
the first whose condition holds switches the state (time in state back to 0); the laws of the
(new) state give joint torques, held over the step while RK4 (or semi-implicit Euler) integrates
the dynamics with the spring-damper ground and any pushes. The state switch is a casadi
`conditional` on the state index, so the whole graph is part of the expression: rolled out by
mapaccum in chunks and compiled to C once per structure (numbers are parameters: changing a
gain or a threshold given as a parameter needs no new compilation).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca

from physanim.control.graph.expressions import parse_condition, parse_number
from physanim.control.graph.schema import (
    PD,
    Attitude,
    Attitude3D,
    BallPD,
    BallTarget,
    FootPlacement,
    FootPlacement3D,
    Graph,
    State,
    Thrust,
)
from physanim.control.graph.sensors import Sensors
from physanim.dynamics.integrators import INTEGRATORS, IntegratorName
from physanim.dynamics.spatial import rotation_from_quaternion
from physanim.models.schema import Model
from physanim.simulation import ArticulatedPlant, Layout, Step

LEG_SINE_LIMIT = 0.8  # foot placement: at most asin(0.8) = 53 degrees of leg angle
AnyLaw = PD | Attitude | Thrust | FootPlacement | BallPD | Attitude3D | FootPlacement3D


@dataclass(frozen=True)
class Push:
    """A force on a body's point (its centre of mass by default) during [start, start + duration)."""

    body: str
    force: tuple[float, float, float]  # N, world frame
    start: float  # s
    duration: float  # s


def law_label(law: AnyLaw) -> str:
    return law.body if isinstance(law, (Attitude, Attitude3D)) else law.joint


def law_labels(state: State) -> list[str]:
    """'<state>.<joint or body>' per law; a second law on the same joint in a state gets '#2', and so on."""
    out: list[str] = []
    for law in state.laws:
        label = f"{state.name}.{law_label(law)}"
        count = sum(1 for x in out if x == label or x.startswith(label + "#"))
        out.append(label if count == 0 else f"{label}#{count + 1}")
    return out


def parameter_table(graph: Graph, pushes: Sequence[Push] = ()) -> dict[str, float]:
    """The flat named parameter vector, in order: the graph's own parameters, then every number written in a
    law as '<state>.<joint or body>.<field>' (see law_labels), then the pushes as
    'push.<k>.fx|fy|fz|start|duration'. Expressions stay as written; they use parameters by name."""
    table = dict(graph.parameters)
    for state in graph.states:
        for label, law in zip(law_labels(state), state.laws, strict=True):
            for field, value in _value_fields(law):
                if not isinstance(value, str):
                    table[f"{label}.{field}"] = float(value)
    for k, push in enumerate(pushes):
        for field, value in zip(("fx", "fy", "fz", "start", "duration"), (*push.force, push.start, push.duration),
                                strict=True):
            table[f"push.{k}.{field}"] = float(value)
    return table


def _value_fields(law: AnyLaw) -> list[tuple[str, float | str]]:
    fields = [(n, getattr(law, n)) for n in ("target", "kp", "kd", "force", "speed", "stance_time", "gain",
                                             "lateral_speed", "width")
              if hasattr(law, n) and not isinstance(getattr(law, n), BallTarget)]
    if isinstance(law, (BallPD, Attitude3D)):
        fields += [(n, getattr(law.target, n)) for n in ("sagittal", "coronal", "twist")]
        if law.heading is not None:
            fields.append(("heading", law.heading))
    if isinstance(law, PD) and law.balance is not None:
        fields += [("cd", law.balance.cd), ("cv", law.balance.cv)]
    if isinstance(law, BallPD) and law.balance is not None:
        fields += [(n, getattr(law.balance, n)) for n in ("cd", "cv", "cd_coronal", "cv_coronal", "limit")]
    return fields


def target_rotation(sagittal: ca.SX, coronal: ca.SX, twist: ca.SX) -> ca.SX:
    """R_d = Rz(sagittal) Rx(coronal) Ry(twist): a ball joint's (or a body's) target in its frame."""
    return ca.mtimes(ca.mtimes(_about(2, sagittal), _about(0, coronal)), _about(1, twist))


def yaw_rotation(psi: ca.SX) -> ca.SX:
    """Ry(psi): the heading frame of yaw psi."""
    return _about(1, psi)


def _about(axis: int, angle: ca.SX) -> ca.SX:
    c, s = ca.cos(angle), ca.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]  # the plane the rotation turns, right-handed about `axis`
    R = ca.SX.eye(3)
    R[i, i], R[j, j], R[i, j], R[j, i] = c, c, -s, s
    return R


def _leg_angle(offset: ca.SX, length: ca.SX) -> ca.SX:
    """The leg's angle from the vertical that puts its foot `offset` out: asin(offset / length), limited."""
    return ca.asin(ca.fmin(ca.fmax(offset / length, -LEG_SINE_LIMIT), LEG_SINE_LIMIT))


def log_rotation(R: ca.SX) -> ca.SX:
    """The rotation vector (axis times angle, angle in [0, pi]) of a rotation matrix: the log map. Exact away
    from a half turn (where the axis is lost and the vector shrinks to zero)."""
    w = 0.5 * ca.vertcat(R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1])  # sin(angle) * axis
    s = ca.norm_2(w)
    angle = ca.atan2(s, (R[0, 0] + R[1, 1] + R[2, 2] - 1) / 2)
    return ca.if_else(s > 1e-12, angle / s, 1.0) * w


def _state_torques(model: Model, graph: Graph, s: int, sensors: Sensors, p: dict[str, ca.SX],
                   labels: list[str]) -> ca.SX:
    """Generalized forces (nv) of state s's laws: PD, thrust and foot placement first, attitude servos last."""
    state = graph.states[s]
    tau = ca.SX.zeros(model.nv, 1)
    per_joint: dict[str, ca.SX] = {}  # 1-DOF joints: the torque; ball joints: the torque in the world (3)
    vel, coords = model.velocity_names(), model.coordinate_names()
    body_of = {b.joint_name: b.name for b in model.bodies}
    axis_of = {b.joint_name: b.joint.axis for b in model.bodies}

    def add_ball(joint: str, torque: ca.SX) -> None:
        """A ball joint's torque, in the child body's frame (its generalized force)."""
        i = vel.index(f"{joint}_wx")
        tau[i:i + 3] += torque
        world = ca.mtimes(sensors.rotation(body_of[joint]), torque)
        per_joint[joint] = per_joint.get(joint, 0) + world

    def world_torque(joint: str) -> ca.SX:
        if joint not in per_joint:
            return ca.SX.zeros(3, 1)
        if f"{joint}_wx" in vel:
            return per_joint[joint]
        return ca.mtimes(sensors.rotation(body_of[joint]), ca.DM(axis_of[joint])) * per_joint[joint]

    def frame_of(k: int, law: BallPD | Attitude3D) -> tuple[ca.SX, bool]:
        """The heading frame's yaw: the law's desired heading, or the current one (True: it moves with the root)."""
        if law.heading is None:
            return sensors.heading, True
        return value(k, "heading", law.heading), False

    def value(law_k: int, field: str, given: float | str) -> ca.SX:
        return sensors.evaluate(parse_number(given)) if isinstance(given, str) else p[f"{labels[law_k]}.{field}"]

    def add(joint: str, torque: ca.SX) -> None:
        per_joint[joint] = per_joint.get(joint, 0) + torque
        tau[vel.index(joint)] += torque

    for k, law in enumerate(state.laws):
        f = lambda field, law=law, k=k: value(k, field, getattr(law, field))  # noqa: E731
        if isinstance(law, PD):
            if law.frame == "world":
                angle, rate = sensors.pitch(body_of[law.joint]), sensors.sensor("pitch_rate", body_of[law.joint])
            else:
                angle, rate = sensors.sensor("angle", law.joint), sensors.sensor("rate", law.joint)
            target = f("target")
            if law.balance is not None:
                b = law.balance
                d = sensors.values["com_x"] - sensors.sensor("x", b.reference)
                cd = value(k, "cd", b.cd)
                cv = value(k, "cv", b.cv)
                target = target + cd * d + cv * sensors.values["com_vx"]
            add(law.joint, f("kp") * (target - angle) - f("kd") * rate)
        elif isinstance(law, Thrust):
            add(law.joint, f("force"))
        elif isinstance(law, FootPlacement):
            speed = sensors.values["com_vx"]
            x_f = speed * f("stance_time") / 2 + f("gain") * (speed - f("speed"))
            leg = sensors.horizontal(sensors.point_position[:, sensors.points.index(law.foot)]
                                     - sensors.joint_origin(body_of[law.joint]))
            length = ca.sqrt(leg[0] ** 2 + leg[1] ** 2)
            phi = ca.atan2(leg[0], -leg[1])  # the leg's angle from the downward vertical, positive forward
            phi_d = ca.asin(ca.fmin(ca.fmax(x_f / length, -LEG_SINE_LIMIT), LEG_SINE_LIMIT))
            add(law.joint, f("kp") * (phi_d - phi) - f("kd") * sensors.rate_of(phi))
        elif isinstance(law, BallPD):
            sagittal, coronal, twist = (value(k, n, getattr(law.target, n)) for n in ("sagittal", "coronal", "twist"))
            if law.balance is not None:
                b = law.balance
                d = sensors.horizontal(sensors.com - sensors.joint_origin(b.reference))
                w = sensors.horizontal(sensors.com_velocity)
                limit = value(k, "limit", b.limit)
                sagittal = sagittal + ca.fmin(ca.fmax(value(k, "cd", b.cd) * d[0] + value(k, "cv", b.cv) * w[0],
                                                      -limit), limit)
                coronal = coronal - ca.fmin(ca.fmax(value(k, "cd_coronal", b.cd_coronal) * d[2]
                                                    + value(k, "cv_coronal", b.cv_coronal) * w[2], -limit), limit)
            R_d = target_rotation(sagittal, coronal, twist)
            if law.frame == "parent":
                iq, iv = coords.index(f"{law.joint}_qw"), vel.index(f"{law.joint}_wx")
                R = ca.vertcat(*[ca.horzcat(*row) for row in
                                 rotation_from_quaternion(*(sensors.q[iq + i] for i in range(4)))])
                error, omega = log_rotation(ca.mtimes(R.T, R_d)), sensors.v[iv:iv + 3]
            else:
                psi, moving = frame_of(k, law)
                R = sensors.rotation(body_of[law.joint])
                error = log_rotation(ca.mtimes(R.T, ca.mtimes(yaw_rotation(psi), R_d)))
                spin = sensors.angular_velocity(body_of[law.joint])
                if moving:
                    spin = spin - ca.vertcat(0, sensors.values["facing_rate"], 0)
                omega = ca.mtimes(R.T, spin)
            add_ball(law.joint, f("kp") * error - f("kd") * omega)
        elif isinstance(law, FootPlacement3D):
            w = sensors.horizontal(sensors.com_velocity)
            x_f = w[0] * f("stance_time") / 2 + f("gain") * (w[0] - f("speed"))
            z_f = f("width") + w[2] * f("stance_time") / 2 + f("gain") * (w[2] - f("lateral_speed"))
            thigh = body_of[law.joint]
            leg = sensors.horizontal(sensors.point_position[:, sensors.points.index(law.foot)]
                                     - sensors.joint_origin(thigh))
            length = ca.norm_2(leg)
            forward, sideways = ca.atan2(leg[0], -leg[1]), ca.atan2(leg[2], -leg[1])  # from the downward vertical

            kp, kd = f("kp"), f("kd")
            swing, side = (kp * (_leg_angle(goal, length) - angle) - kd * sensors.rate_of(angle)
                           for angle, goal in ((forward, x_f), (sideways, z_f)))
            turn = sensors.heading - sensors.yaw(thigh)
            twist = kp * ca.atan2(ca.sin(turn), ca.cos(turn)) - kd * (
                sensors.rate_of(sensors.yaw(thigh)) - sensors.values["facing_rate"])
            # about the heading frame's z (forward swing), y (the thigh's yaw) and x (a turn about +x moves the
            # foot toward -z, hence the sign), then into the world and the thigh's frame
            world = ca.mtimes(yaw_rotation(sensors.heading), ca.vertcat(-side, twist, swing))
            add_ball(law.joint, ca.mtimes(sensors.rotation(thigh).T, world))
    for k, law in enumerate(state.laws):
        if isinstance(law, Attitude3D):
            sagittal, coronal, twist = (value(k, n, getattr(law.target, n)) for n in ("sagittal", "coronal", "twist"))
            psi, moving = frame_of(k, law)
            R_b = sensors.rotation(law.body)
            R_d = ca.mtimes(yaw_rotation(psi), target_rotation(sagittal, coronal, twist))
            error = ca.mtimes(R_b, log_rotation(ca.mtimes(R_b.T, R_d)))  # world
            spin = sensors.angular_velocity(law.body)
            if moving:
                spin = spin - ca.vertcat(0, sensors.values["facing_rate"], 0)
            servo = f("kp") * error - f("kd") * spin  # the torque the body should get (world)
            reaction = -servo - sum((world_torque(j) for j in law.compensate), ca.SX.zeros(3, 1))
            R_c = sensors.rotation(body_of[law.joint])
            i = vel.index(f"{law.joint}_wx")
            tau[i:i + 3] += ca.mtimes(R_c.T, reaction)
    for k, law in enumerate(state.laws):
        if isinstance(law, Attitude):
            f = lambda field, law=law, k=k: value(k, field, getattr(law, field))  # noqa: E731
            servo = f("kp") * (f("target") - sensors.pitch(law.body)) - f("kd") * sensors.sensor("pitch_rate",
                                                                                                     law.body)
            add(law.joint, -servo - sum((per_joint.get(j, 0) for j in law.compensate), ca.SX(0)))
    return tau


def build_step(plant: ArticulatedPlant, graph: Graph, *, dt: float, integrator: IntegratorName = "rk4",
               pushes: Sequence[Push] = ()) -> Step:
    """The graph and the plant as one Step; its layouts name every block of z, p and y."""
    figure, model = plant.figure, plant.figure.model
    nq, nv, nu = figure.nq, figure.nv, figure.nu
    names = list(parameter_table(graph, pushes))
    P = ca.SX.sym("p", len(names))
    p = {n: P[i] for i, n in enumerate(names)}
    nm = len(graph.memory)
    z = ca.SX.sym("z", nq + nv + 3 + nm)
    q, v, mode, time, t = z[:nq], z[nq:nq + nv], z[nq + nv], z[nq + nv + 1], z[nq + nv + 2]
    memory = {name: z[nq + nv + 3 + k] for k, name in enumerate(graph.memory)}
    sensors = Sensors(plant, q, v, t, time, {n: p[n] for n in graph.parameters} | memory)
    # transitions: per state, the first transition whose condition holds; the state itself otherwise
    targets, memory_next = [], dict(memory)
    for s, state in enumerate(graph.states):
        target, none_before = ca.SX(s), mode == s
        for tr in state.transitions:
            holds = sensors.evaluate(parse_condition(tr.condition))
            taken = ca.logic_and(none_before, holds)
            for name, value in tr.set.items():  # read before any update: memories change together
                new = sensors.evaluate(parse_number(value)) if isinstance(value, str) else ca.SX(float(value))
                memory_next[name] = ca.if_else(taken, new, memory_next[name])
            none_before = ca.logic_and(none_before, ca.logic_not(holds))
        for tr in reversed(state.transitions):
            target = ca.if_else(sensors.evaluate(parse_condition(tr.condition)), graph.state_index(tr.to), target)
        targets.append(target)
    new_mode = ca.conditional(mode, targets, mode)
    switched = new_mode != mode
    sensors.values["time"] = ca.if_else(switched, 0.0, time)
    torques = [_state_torques(model, graph, s, sensors, p, law_labels(state)) for s, state in enumerate(graph.states)]
    tau = ca.conditional(new_mode, torques, ca.SX.zeros(nv, 1))
    u = ca.vertcat(*[tau[d.v_index] / d.gear for d in figure.drives]) if nu else ca.SX(0, 1)
    f_push = ca.SX.zeros(6, len(figure.bodies))
    for k, push in enumerate(pushes):
        on = ca.logic_and(t >= p[f"push.{k}.start"], t < p[f"push.{k}.start"] + p[f"push.{k}.duration"])
        force = ca.vertcat(*[p[f"push.{k}.{c}"] for c in ("fx", "fy", "fz")]) * on
        b = figure.bodies.index(push.body)
        point = plant.point(q, v, (push.body, tuple(model.bodies[b].com)))[0]
        f_push[:, b] += ca.vertcat(ca.cross(point, force), force)
    controller = ca.Function("graph_controller", [z, P], [u, f_push, new_mode, sensors.values["time"],
                                                          ca.vertcat(*memory_next.values()) if nm else ca.SX(0, 1)],
                             ["z", "p"], ["u", "f_push", "state", "time", "memory"], {"cse": True})
    qs, vs, us = ca.SX.sym("q", nq), ca.SX.sym("v", nv), ca.SX.sym("u", nu)
    fs = ca.SX.sym("f_push", 6, len(figure.bodies))
    # a 3D figure without pushes skips the external forces (14 % of the humanoid's accelerations); planar figures
    # keep the step they always had (and its compiled C code)
    external = fs if pushes or figure.planar else None
    accelerations = ca.Function("graph_accelerations", [qs, vs, us, fs],
                                [plant.accelerations(qs, vs, u=us, f_ext=external)], {"cse": True})
    Z, PP = ca.MX.sym("z", nq + nv + 3 + nm), ca.MX.sym("p", len(names))
    U, F, S, T, M = controller(Z, PP)
    qm, vm = Z[:nq], Z[nq:nq + nv]
    q1, v1, _ = INTEGRATORS[integrator](lambda c, a, b, s: (accelerations(a, b, U, F), s), plant.qdot,
                                        plant.normalize, qm, vm, ca.MX(0, 1), dt)
    force = ca.vec(plant.contact_forces(qm, vm))
    u_applied = ca.vertcat(*[ca.fmin(ca.fmax(U[i], d.lower), d.upper) for i, d in enumerate(figure.drives)]) \
        if nu else ca.MX(0, 1)
    z_next = ca.vertcat(q1, v1, S, T + dt, Z[nq + nv + 2] + dt, M)
    function = ca.Function("graph_step", [Z, PP], [z_next, ca.vertcat(u_applied, force)], ["z", "p"],
                           ["z_next", "y"])
    x = Layout.of([("q", nq), ("v", nv), ("state", 1), ("time_in_state", 1), ("t", 1), ("memory", nm)])
    y = Layout.of([("controls", nu), ("contact_force", int(force.numel()))])
    return Step(function, x, Layout.of([("parameters", len(names))]), y, float(dt))

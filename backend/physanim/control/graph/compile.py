"""A control graph compiled with the dynamics into ONE step function, (z, p) -> (z_next, y).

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

from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from physanim.control.graph.expressions import parse_condition, parse_number
from physanim.control.graph.schema import PD, Attitude, FootPlacement, Graph, State, Thrust
from physanim.control.graph.sensors import Sensors
from physanim.dynamics import functions as fn
from physanim.dynamics.articulation import articulation
from physanim.dynamics.compile import compile_function
from physanim.dynamics.forces import actuator_forces
from physanim.dynamics.integrators import INTEGRATORS
from physanim.dynamics.joints import entries
from physanim.models.schema import GroundContact, Model

LEG_SINE_LIMIT = 0.8  # foot placement: at most asin(0.8) = 53 degrees of leg angle


@dataclass(frozen=True)
class Push:
    """A force on a body's point (its centre of mass by default) during [start, start + duration)."""

    body: str
    force: tuple[float, float, float]  # N, world frame
    start: float  # s
    duration: float  # s


def law_label(law: PD | Attitude | Thrust | FootPlacement) -> str:
    return law.body if isinstance(law, Attitude) else law.joint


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


def _value_fields(law: PD | Attitude | Thrust | FootPlacement) -> list[tuple[str, float | str]]:
    fields = [(n, getattr(law, n)) for n in ("target", "kp", "kd", "force", "speed", "stance_time", "gain")
              if hasattr(law, n)]
    if isinstance(law, PD) and law.balance is not None:
        fields += [("cd", law.balance.cd), ("cv", law.balance.cv)]
    return fields


def _state_torques(model: Model, graph: Graph, s: int, sensors: Sensors, p: dict[str, ca.SX],
                   labels: list[str]) -> ca.SX:
    """Generalized forces (nv) of state s's laws: PD, thrust and foot placement first, attitude servos last."""
    state = graph.states[s]
    tau = ca.SX.zeros(model.nv, 1)
    per_joint: dict[str, ca.SX] = {}
    vel = model.velocity_names()
    body_of = {b.joint_name: b.name for b in model.bodies}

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
            leg = sensors.point_position[:, sensors.points.index(law.foot)] - sensors.joint_origin(body_of[law.joint])
            length = ca.sqrt(leg[0] ** 2 + leg[1] ** 2)
            phi = ca.atan2(leg[0], -leg[1])  # the leg's angle from the downward vertical, positive forward
            phi_d = ca.asin(ca.fmin(ca.fmax(x_f / length, -LEG_SINE_LIMIT), LEG_SINE_LIMIT))
            add(law.joint, f("kp") * (phi_d - phi) - f("kd") * sensors.rate_of(phi))
    for k, law in enumerate(state.laws):
        if isinstance(law, Attitude):
            f = lambda field, law=law, k=k: value(k, field, getattr(law, field))  # noqa: E731
            servo = f("kp") * (f("target") - sensors.pitch(law.body)) - f("kd") * sensors.sensor("pitch_rate",
                                                                                                     law.body)
            add(law.joint, -servo - sum((per_joint.get(j, 0) for j in law.compensate), ca.SX(0)))
    return tau


@dataclass
class GraphStep:
    function: ca.Function  # (z, p) -> (z_next, y)
    parameters: list[str]  # names of p's entries
    nq: int
    nv: int
    nu: int
    n_contacts: int
    n_memory: int

    @property
    def nz(self) -> int:
        return self.nq + self.nv + 3 + self.n_memory


def build_step(model: Model, graph: Graph, *, dt: float, integrator: str = "rk4",
               ground: GroundContact | None = None, pushes: Sequence[Push] = ()) -> GraphStep:
    art = articulation(model)
    nq, nv, nu = model.nq, model.nv, model.nu
    table = parameter_table(graph, pushes)
    names = list(table)
    P = ca.SX.sym("p", len(names))
    p = {n: P[i] for i, n in enumerate(names)}
    nm = len(graph.memory)
    z = ca.SX.sym("z", nq + nv + 3 + nm)
    q, v, mode, time, t = z[:nq], z[nq:nq + nv], z[nq + nv], z[nq + nv + 1], z[nq + nv + 2]
    memory = {name: z[nq + nv + 3 + k] for k, name in enumerate(graph.memory)}
    sensors = Sensors(model, ground, q, v, t, time, {n: p[n] for n in graph.parameters} | memory)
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
    u = ca.vertcat(*[tau[d.v_index] / d.gear for d in art.drives]) if nu else ca.SX(0, 1)
    f_push = ca.SX.zeros(6, len(model.bodies))
    for k, push in enumerate(pushes):
        on = ca.logic_and(t >= p[f"push.{k}.start"], t < p[f"push.{k}.start"] + p[f"push.{k}.duration"])
        force = ca.vertcat(*[p[f"push.{k}.{c}"] for c in ("fx", "fy", "fz")]) * on
        b = model.bodies.index(next(x for x in model.bodies if x.name == push.body))
        R = ca.reshape(sensors.body_rotation[:, b], 3, 3).T
        point = sensors.body_position[:, b] + ca.mtimes(R, ca.DM(list(model.bodies[b].com)))
        f_push[:, b] += ca.vertcat(ca.cross(point, force), force)
    controller = ca.Function("graph_controller", [z, P], [u, f_push, new_mode, sensors.values["time"],
                                                          ca.vertcat(*memory_next.values()) if nm else ca.SX(0, 1)],
                             ["z", "p"], ["u", "f_push", "state", "time", "memory"], {"cse": True})
    accelerations = _accelerations(model, ground)
    Z, PP = ca.MX.sym("z", nq + nv + 3 + nm), ca.MX.sym("p", len(names))
    U, F, S, T, M = controller(Z, PP)
    qm, vm = Z[:nq], Z[nq:nq + nv]
    q1, v1 = INTEGRATORS[integrator](fn.configuration_rate_function(art), lambda a, b: accelerations(a, b, U, F),
                                     fn.normalize_function(art), qm, vm, dt)
    contacts = ground is not None and bool(art.contacts)
    Fc = ca.reshape(fn.ground_force_function(art, ground)(qm, vm), -1, 1) if contacts else ca.MX(0, 1)
    u_applied = ca.vertcat(*[ca.fmin(ca.fmax(U[i], d.lower), d.upper) for i, d in enumerate(art.drives)]) \
        if nu else ca.MX(0, 1)
    z_next = ca.vertcat(q1, v1, S, T + dt, Z[nq + nv + 2] + dt, M)
    step = ca.Function("graph_step", [Z, PP], [z_next, ca.vertcat(u_applied, Fc)], ["z", "p"], ["z_next", "y"])
    return GraphStep(step, names, nq, nv, nu, len(art.contacts) if contacts else 0, nm)


def _accelerations(model: Model, ground: GroundContact | None) -> ca.Function:
    """(q, v, u, f_push) -> a: actuators (clipped), passive joint forces, the ground and external forces."""
    art = articulation(model)
    q, v, u = ca.SX.sym("q", model.nq), ca.SX.sym("v", model.nv), ca.SX.sym("u", model.nu)
    f = ca.SX.sym("f_push", 6, len(model.bodies))
    tau = ca.vertcat(*[ca.SX(x) if isinstance(x, float | int) else x for x in actuator_forces(art, entries(u))])
    f_ext = f
    if ground is not None and art.contacts:
        position = fn.contact_function(art)(q, v)[0]
        force = fn.ground_force_function(art, ground)(q, v)
        bodies = list(art.bodies)
        columns = [ca.SX.zeros(6, 1) for _ in bodies]
        for k, c in enumerate(art.contacts):
            columns[bodies.index(c.body)] += ca.vertcat(ca.cross(position[:, k], force[:, k]), force[:, k])
        f_ext = f + ca.horzcat(*columns)
    a = fn.forward_dynamics_function(art)(q, v, tau, f_ext)
    return ca.Function("graph_accelerations", [q, v, u, f], [a], {"cse": True})


class GraphRollout:
    """CHUNK steps per call of the compiled mapaccum, chunk after chunk through Function.buffer()."""

    CHUNK = 256

    def __init__(self, step: GraphStep, *, compiled: bool = True):
        self.step = step
        chunk = step.function.mapaccum("graph_rollout", self.CHUNK)
        self.function = compile_function(chunk) if compiled else chunk
        self.ny = step.function.size1_out(1)

    def __call__(self, z0: np.ndarray, p: np.ndarray, n: int, *, start: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """States after each of n steps (n, nz) and the outputs of each step (n, ny)."""
        k, nz = self.CHUNK, self.step.nz
        chunks = -(-n // k)
        P = np.ascontiguousarray(np.tile(np.asarray(p, dtype=float), (k, 1)))
        Z, Y = np.empty((chunks * k, nz)), np.empty((chunks * k, self.ny))
        z = np.array(z0, dtype=float)
        buffer, evaluate = self.function.buffer()
        buffer.set_arg(1, memoryview(P))
        for c in range(chunks):
            rows = slice(c * k, (c + 1) * k)
            buffer.set_arg(0, memoryview(z))
            buffer.set_res(0, memoryview(Z[rows]))
            buffer.set_res(1, memoryview(Y[rows]))
            evaluate()
            z = Z[(c + 1) * k - 1].copy()
        return Z[:n], Y[:n]


_cache: OrderedDict[str, GraphRollout] = OrderedDict()


def cached_rollout(key: str, build: Callable[[], GraphStep]) -> GraphRollout:
    """One compiled rollout per graph structure (model, laws and conditions, dt) in this process."""
    if key not in _cache:
        _cache[key] = GraphRollout(build())
        if len(_cache) > 16:
            _cache.popitem(last=False)
    _cache.move_to_end(key)
    return _cache[key]

"""Configurations off the flat: quaternions of ball and free joints in a transcription.

A figure's q has nq entries and its v nv: a ball joint's q is a unit quaternion [w, x, y, z] and its
v the angular velocity in the body frame (3); a free joint adds the position of its origin (world)
and its linear velocity (body frame). What the transcriptions need of that, as CasADi expressions:

- `Manifold.of(figure)`: where each quaternion sits in q and its angular velocity in v, which
  coordinates are flat (q' = v, or a free joint's position with p' = R v);
- the quaternion of a node is its variable divided by its norm (`unit`), with the norm held at one
  by a gauge row (`gauge`): every expression sees a quaternion of unit length to rounding, whatever
  the iterate, and the scaling the division leaves free is pinned, so the NLP has no flat direction;
- `difference(a, b)` (nv rows): zero exactly when two configurations are equal, a rotation compared
  with the vector part of a* b (zero for b = a and b = -a: the double cover);
- `log(r)`: the rotation vector of a unit quaternion, equal for r and -r (2 atan(|u| / w) u / |u|);
- `dexp_inv(xi, w)`: the rate of a rotation vector xi that turns with body angular velocity w,
  R = R0 Exp(xi), xi' = J_r(xi)^-1 w.

Both branches of each smooth function are finite everywhere (the exact one on a safe argument, a
series below its threshold), so their derivatives never meet 0/0.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from physanim.dynamics.figure import Figure


def qmul(a: ca.SX, b: ca.SX) -> ca.SX:
    """The Hamilton product a b of quaternions [w, x, y, z]."""
    aw, ax, ay, az = (a[i] for i in range(4))
    bw, bx, by, bz = (b[i] for i in range(4))
    return ca.vertcat(aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                      aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def conj(a: ca.SX) -> ca.SX:
    return ca.vertcat(a[0], -a[1], -a[2], -a[3])


def unit(rho: ca.SX) -> ca.SX:
    return rho / ca.sqrt(ca.sumsqr(rho))


def rotation(q: ca.SX) -> ca.SX:
    """The rotation matrix of a unit quaternion (body to world)."""
    w, x, y, z = (q[i] for i in range(4))
    return ca.vertcat(
        ca.horzcat(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
        ca.horzcat(2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
        ca.horzcat(2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))


def _smooth(z: ca.SX, threshold: float, exact, series: list[float]) -> ca.SX:  # noqa: ANN001
    """f(z): exact(z) above the threshold, its Taylor series in z below (each finite on the other side)."""
    safe = ca.if_else(z > threshold, z, 2 * threshold)
    tail = sum(c * z ** k for k, c in enumerate(series))
    return ca.if_else(z > threshold, exact(safe), tail)


def log(r: ca.SX) -> ca.SX:
    """The rotation vector (rad) of a unit quaternion r, the same for r and -r; smooth for rotations below pi."""
    u = r[1:4]
    z = ca.sumsqr(u) / r[0] ** 2  # tan^2 of half the angle
    g = _smooth(z, 1e-3, lambda s: ca.atan(ca.sqrt(s)) / ca.sqrt(s), [1.0, -1 / 3, 1 / 5, -1 / 7, 1 / 9])
    return 2 * g / r[0] * u


def exp(xi: ca.SX) -> ca.SX:
    """The unit quaternion of a rotation vector xi (rad): [cos(|xi|/2), sin(|xi|/2) xi / |xi|]."""
    t2 = ca.sumsqr(xi)
    c = _smooth(t2, 1e-3, lambda s: ca.cos(ca.sqrt(s) / 2), [1.0, -1 / 8, 1 / 384, -1 / 46080, 1 / 10321920])
    s = _smooth(t2, 1e-3, lambda s: ca.sin(ca.sqrt(s) / 2) / ca.sqrt(s),
                [0.5, -1 / 48, 1 / 3840, -1 / 645120, 1 / 185794560])
    return ca.vertcat(c, s * xi)


def dexp_inv(xi: ca.SX, w: ca.SX) -> ca.SX:
    """J_r(xi)^-1 w = w + xi x w / 2 + c(|xi|) xi x (xi x w), c = 1/t^2 - (1 + cos t) / (2 t sin t):
    the rate of xi for R0 Exp(xi) turning at body angular velocity w (smooth for |xi| below 2 pi)."""
    t2 = ca.sumsqr(xi)
    c = _smooth(t2, 1e-2, lambda s: 1 / s - (1 + ca.cos(ca.sqrt(s))) / (2 * ca.sqrt(s) * ca.sin(ca.sqrt(s))),
                [1 / 12, 1 / 720, 1 / 30240, 1 / 1209600])
    cross = ca.cross(xi, w)
    return w + cross / 2 + c * ca.cross(xi, cross)


@dataclass(frozen=True)
class Manifold:
    """Where a figure's configuration leaves the flat: its quaternions and the free joints' positions."""

    nq: int
    nv: int
    flat: tuple[tuple[int, int], ...]  # (q index, v index) of each coordinate with q' = v
    positions: tuple[tuple[int, int, int], ...]  # a free joint: (q index of x, v index of vx, q index of its qw)
    rotations: tuple[tuple[int, int], ...]  # each ball and free joint: (q index of qw, v index of wx)
    tangent_names: tuple[str, ...]  # nv names of the rows a difference of configurations has

    @classmethod
    def of(cls, figure: Figure) -> Manifold:
        flat, positions, rotations = [], [], []
        for lk in figure.articulation.links:
            iq, iv = lk.q_index, lk.v_index
            if lk.kind in ("revolute", "prismatic"):
                flat.append((iq, iv))
            elif lk.kind == "ball":
                rotations.append((iq, iv))
            else:
                positions.append((iq, iv, iq + 3))
                rotations.append((iq + 3, iv + 3))
        names = [""] * figure.nv
        for iq, iv in flat:
            names[iv] = figure.coordinates[iq]
        for iq, iv, _ in positions:
            names[iv: iv + 3] = figure.coordinates[iq: iq + 3]
        for iq, iv in rotations:
            joint = figure.coordinates[iq].removesuffix("_qw")
            names[iv: iv + 3] = [f"{joint}_r{a}" for a in "xyz"]
        return cls(figure.nq, figure.nv, tuple(flat), tuple(positions), tuple(rotations), tuple(names))

    @property
    def curved(self) -> bool:
        return bool(self.rotations)

    @property
    def quaternion_indices(self) -> list[int]:
        return [iq + k for iq, _ in self.rotations for k in range(4)]

    def configuration(self, rho: ca.SX) -> ca.SX:
        """q of a node from its variables: each quaternion divided by its norm (the rest as it is)."""
        if not self.curved:
            return rho
        parts = ca.vertsplit(rho)
        for iq, _ in self.rotations:
            parts[iq: iq + 4] = ca.vertsplit(unit(rho[iq: iq + 4]))
        return ca.vertcat(*parts)

    def velocity_indices(self, q_indices: list[int]) -> list[int]:
        """The v entries of these coordinates (a quaternion's four give its three angular velocities)."""
        to_v = {iq: [iv] for iq, iv in self.flat} | {iq + k: [iv + k] for iq, iv, _ in self.positions for k in range(3)}
        to_v |= {iq: [iv, iv + 1, iv + 2] for iq, iv in self.rotations} | {
            iq + k: [] for iq, _ in self.rotations for k in range(1, 4)}
        return [iv for iq in q_indices for iv in to_v[iq]]

    def gauge(self, rho: ca.SX) -> ca.SX:
        """|rho_quaternion|^2 - 1 for each quaternion of a node's variables (rows held at zero)."""
        return ca.vertcat(*[ca.sumsqr(rho[iq: iq + 4]) - 1 for iq, _ in self.rotations])

    def gauge_labels(self, figure: Figure) -> list[str]:
        return [figure.coordinates[iq].removesuffix("_qw") + " |q|" for iq, _ in self.rotations]

    def difference(self, a: ca.SX, b: ca.SX) -> ca.SX:
        """nv rows, zero exactly where configurations a and b are equal (a rotation's vector part of a* b)."""
        out = [ca.SX(0)] * self.nv
        for iq, iv in self.flat:
            out[iv] = b[iq] - a[iq]
        for iq, iv, _ in self.positions:
            out[iv: iv + 3] = ca.vertsplit(b[iq: iq + 3] - a[iq: iq + 3])
        for iq, iv in self.rotations:
            out[iv: iv + 3] = ca.vertsplit(qmul(conj(a[iq: iq + 4]), b[iq: iq + 4])[1:4])
        return ca.vertcat(*out)

    def differences(self, q_prev: ca.SX, q: ca.SX, q_next: ca.SX, hl: ca.SX, hr: ca.SX
                    ) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
        """Finite differences on the manifold at a knot: (v, a, v_left, v_right), every one in v's frame.

        Each interval turns at a constant body angular velocity, w = log(q_j* q_j+1) / h, which is the
        exponential map q_j+1 = q_j exp(w h) read backwards; the knot's v is the central difference (the
        intervals' rates weighted as in the flat case), a the difference of the two. A free joint's position
        is differenced in the world and turned into the body frame: v = R' p', a = R' p'' - w x v."""
        vl, vr = [ca.SX(0)] * self.nv, [ca.SX(0)] * self.nv
        v, a = [ca.SX(0)] * self.nv, [ca.SX(0)] * self.nv
        span = hl + hr

        def put(target: list, iv: int, value: ca.SX) -> None:
            target[iv: iv + value.numel()] = ca.vertsplit(value)

        for iq, iv in self.flat:
            wl, wr = (q[iq] - q_prev[iq]) / hl, (q_next[iq] - q[iq]) / hr
            put(vl, iv, wl), put(vr, iv, wr)
            put(v, iv, (hl * wl + hr * wr) / span), put(a, iv, 2 * (wr - wl) / span)
        for iq, iv in self.rotations:
            wl = log(qmul(conj(q_prev[iq: iq + 4]), q[iq: iq + 4])) / hl
            wr = log(qmul(conj(q[iq: iq + 4]), q_next[iq: iq + 4])) / hr
            put(vl, iv, wl), put(vr, iv, wr)
            put(v, iv, (hl * wl + hr * wr) / span), put(a, iv, 2 * (wr - wl) / span)
        for iq, iv, iquat in self.positions:
            Rt = rotation(q[iquat: iquat + 4]).T
            pl, pr = (q[iq: iq + 3] - q_prev[iq: iq + 3]) / hl, (q_next[iq: iq + 3] - q[iq: iq + 3]) / hr
            omega = ca.vertcat(*v[iv + 3: iv + 6])
            body = ca.mtimes(Rt, (hl * pl + hr * pr) / span)
            put(v, iv, body)
            put(a, iv, ca.mtimes(Rt, 2 * (pr - pl) / span) - ca.cross(omega, body))
            put(vl, iv, ca.mtimes(Rt, pl))
            put(vr, iv, ca.mtimes(Rt, pr))
        return ca.vertcat(*v), ca.vertcat(*a), ca.vertcat(*vl), ca.vertcat(*vr)


def aligned(q: np.ndarray, starts: list[int] | tuple[int, ...]) -> np.ndarray:
    """Samples of q (N, nq) with each quaternion normalized (identity where it is zero) and its sign chosen
    to stay in the previous sample's hemisphere, so that consecutive samples are near, not antipodal."""
    q = np.array(q, dtype=float)
    for i in starts:
        block = q[:, i:i + 4]
        norm = np.linalg.norm(block, axis=1, keepdims=True)
        block = np.where(norm > 1e-12, block / np.maximum(norm, 1e-300), [1.0, 0.0, 0.0, 0.0])
        for k in range(1, len(block)):
            if np.dot(block[k], block[k - 1]) < 0:
                block[k] = -block[k]
        q[:, i:i + 4] = block
    return q


def slerp(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    """The unit quaternion a fraction s of the way from a to b along the shorter arc."""
    a, b = np.asarray(a, float) / np.linalg.norm(a), np.asarray(b, float) / np.linalg.norm(b)
    if np.dot(a, b) < 0:
        b = -b
    angle = np.arccos(np.clip(np.dot(a, b), -1.0, 1.0))
    if angle < 1e-9:
        return a
    return (np.sin((1 - s) * angle) * a + np.sin(s * angle) * b) / np.sin(angle)

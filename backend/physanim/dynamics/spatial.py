"""Spatial (6D) algebra of Featherstone's *Rigid Body Dynamics Algorithms*, on scalars of any kind.

A scalar is a Python float or a CasADi scalar (SX, MX or DM). Model constants stay Python
floats, and the helpers below fold them in Python: a product with a constant 0 never reaches
CasADi. That keeps the expression graphs small (a planar model rotating about z builds no
out-of-plane terms at all) and lets the same code run on numbers, symbols or both.

Conventions (Featherstone's):
- a motion vector (twist, acceleration) is (angular, linear), each a 3-tuple;
- a force vector (wrench) is (moment, force);
- a transform `Transform(E, r)` maps coordinates of frame A to frame B, where E rotates A
  coordinates into B coordinates and r is the origin of B expressed in A;
- a 3x3 matrix is a tuple of three row tuples.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

Scalar = Any  # float | casadi.SX | casadi.MX | casadi.DM
Vec3 = tuple[Scalar, Scalar, Scalar]
Mat3 = tuple[Vec3, Vec3, Vec3]
Motion = tuple[Vec3, Vec3]
Force = tuple[Vec3, Vec3]

ZERO3: Vec3 = (0.0, 0.0, 0.0)
IDENTITY3: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
ZERO_MOTION: Motion = (ZERO3, ZERO3)


# --- scalars, folding constants -------------------------------------------------------------


def _const(a: Scalar) -> bool:
    return isinstance(a, (int, float))


def mul(a: Scalar, b: Scalar) -> Scalar:
    if _const(a):
        if a == 0:
            return 0.0
        if a == 1:
            return b
        if a == -1:
            return 0.0 - b if _const(b) else -b
    if _const(b):
        if b == 0:
            return 0.0
        if b == 1:
            return a
        if b == -1:
            return -a
    return a * b


def add(a: Scalar, b: Scalar) -> Scalar:
    if _const(a) and a == 0:
        return b
    if _const(b) and b == 0:
        return a
    return a + b


def sub(a: Scalar, b: Scalar) -> Scalar:
    if _const(b) and b == 0:
        return a
    if _const(a) and a == 0:
        return -b
    return a - b


def neg(a: Scalar) -> Scalar:
    return 0.0 - a if _const(a) else -a


def div(a: Scalar, b: Scalar) -> Scalar:
    if _const(a) and a == 0:
        return 0.0
    if _const(b) and b == 1:
        return a
    return a / b


def total(terms: list[Scalar]) -> Scalar:
    out: Scalar = 0.0
    for t in terms:
        out = add(out, t)
    return out


# --- 3-vectors and 3x3 matrices ----------------------------------------------------------------


def vadd(a: Vec3, b: Vec3) -> Vec3:
    return (add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2]))


def vsub(a: Vec3, b: Vec3) -> Vec3:
    return (sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2]))


def vscale(s: Scalar, a: Vec3) -> Vec3:
    return (mul(s, a[0]), mul(s, a[1]), mul(s, a[2]))


def vneg(a: Vec3) -> Vec3:
    return (neg(a[0]), neg(a[1]), neg(a[2]))


def dot(a: Vec3, b: Vec3) -> Scalar:
    return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))


def cross(a: Vec3, b: Vec3) -> Vec3:
    return (
        sub(mul(a[1], b[2]), mul(a[2], b[1])),
        sub(mul(a[2], b[0]), mul(a[0], b[2])),
        sub(mul(a[0], b[1]), mul(a[1], b[0])),
    )


def matvec(m: Mat3, a: Vec3) -> Vec3:
    return (dot(m[0], a), dot(m[1], a), dot(m[2], a))


def transpose(m: Mat3) -> Mat3:
    return ((m[0][0], m[1][0], m[2][0]), (m[0][1], m[1][1], m[2][1]), (m[0][2], m[1][2], m[2][2]))


def mattvec(m: Mat3, a: Vec3) -> Vec3:
    """m^T a, without building the transpose."""
    return matvec(transpose(m), a)


def matmul(a: Mat3, b: Mat3) -> Mat3:
    bt = transpose(b)
    return tuple(tuple(dot(a[i], bt[j]) for j in range(3)) for i in range(3))  # type: ignore[return-value]


def madd(a: Mat3, b: Mat3) -> Mat3:
    return tuple(vadd(a[i], b[i]) for i in range(3))  # type: ignore[return-value]


def msub(a: Mat3, b: Mat3) -> Mat3:
    return tuple(vsub(a[i], b[i]) for i in range(3))  # type: ignore[return-value]


def skew(a: Vec3) -> Mat3:
    """The matrix a× with (a×) b = a × b."""
    return ((0.0, neg(a[2]), a[1]), (a[2], 0.0, neg(a[0])), (neg(a[1]), a[0], 0.0))


def rotation_about(axis: Vec3, c: Scalar, s: Scalar) -> Mat3:
    """Rotation matrix (child axes in parent coordinates) by the angle with cosine c, sine s about a unit axis."""
    x, y, z = axis
    k = sub(1.0, c)
    return (
        (add(c, mul(k, x * x)), sub(mul(k, x * y), mul(s, z)), add(mul(k, x * z), mul(s, y))),
        (add(mul(k, x * y), mul(s, z)), add(c, mul(k, y * y)), sub(mul(k, y * z), mul(s, x))),
        (sub(mul(k, x * z), mul(s, y)), add(mul(k, y * z), mul(s, x)), add(c, mul(k, z * z))),
    )


def rotation_from_quaternion(w: Scalar, x: Scalar, y: Scalar, z: Scalar) -> Mat3:
    """Rotation matrix of the quaternion [w, x, y, z] divided by its norm.

    Dividing by the squared norm keeps the matrix a rotation when an integrator stage hands in
    a quaternion that has drifted off the unit sphere.
    """
    n2 = add(add(mul(w, w), mul(x, x)), add(mul(y, y), mul(z, z)))
    s = div(2.0, n2)
    xx, yy, zz = mul(s, mul(x, x)), mul(s, mul(y, y)), mul(s, mul(z, z))
    xy, xz, yz = mul(s, mul(x, y)), mul(s, mul(x, z)), mul(s, mul(y, z))
    wx, wy, wz = mul(s, mul(w, x)), mul(s, mul(w, y)), mul(s, mul(w, z))
    return (
        (sub(1.0, add(yy, zz)), sub(xy, wz), add(xz, wy)),
        (add(xy, wz), sub(1.0, add(xx, zz)), sub(yz, wx)),
        (sub(xz, wy), add(yz, wx), sub(1.0, add(xx, yy))),
    )


# --- motion and force vectors -----------------------------------------------------------------


def madd6(a: Motion, b: Motion) -> Motion:
    return (vadd(a[0], b[0]), vadd(a[1], b[1]))


def msub6(a: Motion, b: Motion) -> Motion:
    return (vsub(a[0], b[0]), vsub(a[1], b[1]))


def scale6(s: Scalar, a: Motion) -> Motion:
    return (vscale(s, a[0]), vscale(s, a[1]))


def dot6(m: Motion, f: Force) -> Scalar:
    """Power of force f on motion m (or any column of S against a force)."""
    return add(dot(m[0], f[0]), dot(m[1], f[1]))


def cross_motion(v: Motion, m: Motion) -> Motion:
    """v ×m m: rate of change of motion vector m carried by a frame moving with twist v."""
    w, vo = v
    return (cross(w, m[0]), vadd(cross(w, m[1]), cross(vo, m[0])))


def cross_force(v: Motion, f: Force) -> Force:
    """v ×f f: the dual cross product acting on forces."""
    w, vo = v
    return (vadd(cross(w, f[0]), cross(vo, f[1])), cross(w, f[1]))


# --- transforms -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Transform:
    """Plücker transform from frame A to frame B: E rotates A coordinates into B, r = origin of B in A."""

    E: Mat3 = IDENTITY3
    r: Vec3 = ZERO3

    def motion(self, m: Motion) -> Motion:
        """B_X_A m: a motion vector in A coordinates re-expressed in B."""
        w, v = m
        return (matvec(self.E, w), matvec(self.E, vsub(v, cross(self.r, w))))

    def motion_inverse(self, m: Motion) -> Motion:
        """A_X_B m: a motion vector in B coordinates re-expressed in A."""
        w = mattvec(self.E, m[0])
        return (w, vadd(mattvec(self.E, m[1]), cross(self.r, w)))

    def force(self, f: Force) -> Force:
        """B_X*_A f: a force in A coordinates re-expressed in B."""
        n, fo = f
        return (matvec(self.E, vsub(n, cross(self.r, fo))), matvec(self.E, fo))

    def force_transpose(self, f: Force) -> Force:
        """(B_X_A)^T f: a force in B coordinates re-expressed in A (child to parent in the algorithms)."""
        fo = mattvec(self.E, f[1])
        return (vadd(mattvec(self.E, f[0]), cross(self.r, fo)), fo)

    def point_inverse(self, p: Vec3) -> Vec3:
        """A point given in B coordinates, in A coordinates."""
        return vadd(mattvec(self.E, p), self.r)

    def then(self, other: Transform) -> Transform:
        """The transform A -> C of `other` (B -> C) applied after `self` (A -> B)."""
        return Transform(matmul(other.E, self.E), vadd(self.r, mattvec(self.E, other.r)))

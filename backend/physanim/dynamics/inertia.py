"""Spatial inertias: rigid bodies (mass, first moment, rotational inertia) and articulated bodies (6x6)."""

from __future__ import annotations

from dataclasses import dataclass

from physanim.dynamics.spatial import (
    Force,
    Mat3,
    Motion,
    Scalar,
    Transform,
    Vec3,
    add,
    cross,
    madd,
    matmul,
    mattvec,
    matvec,
    msub,
    mul,
    skew,
    total,
    transpose,
    vadd,
    vscale,
    vsub,
)


def sym3(xx: Scalar, yy: Scalar, zz: Scalar, xy: Scalar, xz: Scalar, yz: Scalar) -> Mat3:
    return ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz))


@dataclass(frozen=True)
class RigidInertia:
    """Spatial inertia of a rigid body: mass m, first moment h = m c, rotational inertia Ibar about the origin."""

    m: Scalar
    h: Vec3
    Ibar: Mat3

    @staticmethod
    def from_com(mass: float, com: Vec3, inertia_com: Mat3) -> RigidInertia:
        """From mass, centre of mass and the rotational inertia about the centre of mass (same axes)."""
        cx = skew(com)
        shift = matmul(cx, cx)  # c× c× = c c^T - |c|^2 1, so Ibar = Ic - m c× c×
        return RigidInertia(mass, vscale(mass, com), msub(inertia_com, tuple(vscale(mass, row) for row in shift)))

    def apply(self, m: Motion) -> Force:
        w, v = m
        return (vadd(matvec(self.Ibar, w), cross(self.h, v)), vsub(vscale(self.m, v), cross(self.h, w)))

    def __add__(self, other: RigidInertia) -> RigidInertia:
        return RigidInertia(add(self.m, other.m), vadd(self.h, other.h), madd(self.Ibar, other.Ibar))

    def to_parent(self, X: Transform) -> RigidInertia:
        """X^T I X: this inertia (child coordinates) expressed in the parent frame of X."""
        h = mattvec(X.E, self.h)
        Ibar = matmul(transpose(X.E), matmul(self.Ibar, X.E))
        rx, hx = skew(X.r), skew(h)
        mrr = tuple(vscale(self.m, row) for row in matmul(rx, rx))
        Ibar = msub(msub(msub(Ibar, matmul(rx, hx)), matmul(hx, rx)), mrr)  # type: ignore[arg-type]
        return RigidInertia(self.m, vadd(h, vscale(self.m, X.r)), Ibar)

    def articulated(self) -> ArticulatedInertia:
        return ArticulatedInertia(self.Ibar, skew(self.h), ((self.m, 0.0, 0.0), (0.0, self.m, 0.0), (0.0, 0.0, self.m)))


@dataclass(frozen=True)
class ArticulatedInertia:
    """A symmetric 6x6 inertia [[A, B], [B^T, C]] (articulated-body inertias are not rigid-body ones)."""

    A: Mat3
    B: Mat3
    C: Mat3

    def apply(self, m: Motion) -> Force:
        w, v = m
        return (vadd(matvec(self.A, w), matvec(self.B, v)), vadd(mattvec(self.B, w), matvec(self.C, v)))

    def __add__(self, other: ArticulatedInertia) -> ArticulatedInertia:
        return ArticulatedInertia(madd(self.A, other.A), madd(self.B, other.B), madd(self.C, other.C))

    def minus_outer(self, U: list[Force], Dinv: list[list[Scalar]]) -> ArticulatedInertia:
        """I - U D^-1 U^T for the columns U of I S and D^-1 = (S^T I S)^-1."""
        k = len(U)
        # W = U D^-1, column by column
        W = [
            (
                tuple(total([mul(U[j][0][r], Dinv[j][i]) for j in range(k)]) for r in range(3)),
                tuple(total([mul(U[j][1][r], Dinv[j][i]) for j in range(k)]) for r in range(3)),
            )
            for i in range(k)
        ]

        def block(p: int, q: int) -> Mat3:
            return tuple(  # type: ignore[return-value]
                tuple(total([mul(W[i][p][r], U[i][q][c]) for i in range(k)]) for c in range(3)) for r in range(3)
            )

        return ArticulatedInertia(msub(self.A, block(0, 0)), msub(self.B, block(0, 1)), msub(self.C, block(1, 1)))

    def to_parent(self, X: Transform) -> ArticulatedInertia:
        """X^T I X in the parent frame of X, done blockwise: rotate, then shift the origin by r."""
        Et = transpose(X.E)
        A = matmul(Et, matmul(self.A, X.E))
        B = matmul(Et, matmul(self.B, X.E))
        C = matmul(Et, matmul(self.C, X.E))
        rx = skew(X.r)
        Brx = matmul(B, rx)
        A = msub(msub(A, Brx), transpose(Brx))
        A = msub(A, matmul(rx, matmul(C, rx)))
        return ArticulatedInertia(_symmetrize(A), madd(B, matmul(rx, C)), _symmetrize(C))


def _symmetrize(m: Mat3) -> Mat3:
    """Reuse the upper triangle for the lower one, so that both halves are the same expression."""
    return ((m[0][0], m[0][1], m[0][2]), (m[0][1], m[1][1], m[1][2]), (m[0][2], m[1][2], m[2][2]))

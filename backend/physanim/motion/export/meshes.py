"""Display geometry as triangle meshes, as the page draws it (three.js's shapes, the same segment counts),
so an exported figure looks like the one in the studio.

Spheres, capsules and cylinders are surfaces of revolution about the local y axis: a profile in the
(radius, height) half-plane swept round. Every mesh has vertex normals (smooth on curved surfaces, one
per face on flat ones) and triangles wound counter-clockwise seen from outside, as glTF asks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from physanim.models.geometry import Geometry

SPHERE_SEGMENTS = (32, 16)  # around, pole to pole: three.SphereGeometry(r, 32, 16) as bodies.js draws it
CAPSULE_SEGMENTS = (24, 8)  # around, per quarter circle of a cap: three.CapsuleGeometry(r, l, 8, 24)
CYLINDER_SEGMENTS = 32
Profile = list[tuple[float, float, float, float]]  # (radius, y, normal_radius, normal_y) from the bottom up


@dataclass(frozen=True)
class TriangleMesh:
    positions: np.ndarray  # (n, 3) float
    normals: np.ndarray  # (n, 3) unit
    triangles: np.ndarray  # (m, 3) vertex indices, counter-clockwise from outside


def lathe(profile: Profile, segments: int) -> TriangleMesh:
    """Sweep a profile of (radius, y, normal_radius, normal_y) points, listed from the bottom up, round the y
    axis. A point on the axis (radius 0) is a pole: its quads become single triangles."""
    theta = 2.0 * np.pi * np.arange(segments) / segments
    s, c = np.sin(theta), np.cos(theta)
    positions, normals = [], []
    for r, y, nr, ny in profile:
        positions.append(np.column_stack([r * s, np.full(segments, y), r * c]))
        normals.append(np.column_stack([nr * s, np.full(segments, ny), nr * c]))
    triangles = []
    for i in range(len(profile) - 1):
        j = np.arange(segments)
        a, b = i * segments + j, (i + 1) * segments + j  # this ring and the one above
        d, cc = i * segments + (j + 1) % segments, (i + 1) * segments + (j + 1) % segments
        if profile[i][0] > 0.0:  # (a, d, c) collapses when the lower ring is a pole
            triangles.append(np.column_stack([a, d, cc]))
        if profile[i + 1][0] > 0.0:  # (a, c, b) collapses when the upper ring is a pole
            triangles.append(np.column_stack([a, cc, b]))
    n = np.concatenate(normals)
    return TriangleMesh(np.concatenate(positions), n / np.linalg.norm(n, axis=1, keepdims=True),
                        np.concatenate(triangles))


def arc(radius: float, centre_y: float, start: float, stop: float, steps: int) -> Profile:
    """Profile points on a circle of `radius` about (0, centre_y), latitudes from `start` to `stop` (rad)."""
    return [(radius * np.cos(a), centre_y + radius * np.sin(a), np.cos(a), np.sin(a))
            for a in np.linspace(start, stop, steps + 1)]


def sphere(radius: float) -> TriangleMesh:
    around, rings = SPHERE_SEGMENTS
    profile = arc(radius, 0.0, -np.pi / 2, np.pi / 2, rings)
    return lathe(pole_ends(profile), around)


def capsule(radius: float, length: float) -> TriangleMesh:
    around, cap = CAPSULE_SEGMENTS
    half = length / 2.0
    # the equator is listed twice (bottom cap's top, top cap's bottom): the straight part joins them
    profile = arc(radius, -half, -np.pi / 2, 0.0, cap) + arc(radius, half, 0.0, np.pi / 2, cap)
    return lathe(pole_ends(profile), around)


def cylinder(radius: float, length: float) -> TriangleMesh:
    half = length / 2.0
    # three sweeps, since the edges are sharp: the caps' rims are the side's points with the caps' normals
    return merge([lathe([(0.0, -half, 0.0, -1.0), (radius, -half, 0.0, -1.0)], CYLINDER_SEGMENTS),
                  lathe([(radius, -half, 1.0, 0.0), (radius, half, 1.0, 0.0)], CYLINDER_SEGMENTS),
                  lathe([(radius, half, 0.0, 1.0), (0.0, half, 0.0, 1.0)], CYLINDER_SEGMENTS)])


def merge(meshes: list[TriangleMesh]) -> TriangleMesh:
    starts = np.cumsum([0] + [len(m.positions) for m in meshes[:-1]])
    return TriangleMesh(np.concatenate([m.positions for m in meshes]), np.concatenate([m.normals for m in meshes]),
                        np.concatenate([m.triangles + k for m, k in zip(meshes, starts, strict=True)]))


def pole_ends(profile: Profile) -> Profile:
    """The first and last points exactly on the axis (cos(+-pi/2) is 6e-17, not 0)."""
    (_, y0, _, ny0), (_, y1, _, ny1) = profile[0], profile[-1]
    return [(0.0, y0, 0.0, ny0)] + profile[1:-1] + [(0.0, y1, 0.0, ny1)]


def box(x: float, y: float, z: float) -> TriangleMesh:
    half = np.array([x, y, z]) / 2.0
    positions, normals, triangles = [], [], []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3  # (u, v, axis) is right-handed, so u x v points out on the + face
        for sign in (1.0, -1.0):
            corners = np.zeros((4, 3))
            corners[:, axis] = sign
            corners[:, u] = [-1, 1, 1, -1]
            corners[:, v] = [-1, -1, 1, 1]
            k = len(positions) * 4
            positions.append(corners * half)
            normals.append(np.tile(np.eye(3)[axis] * sign, (4, 1)))
            order = [[0, 1, 2], [0, 2, 3]] if sign > 0 else [[0, 2, 1], [0, 3, 2]]
            triangles.append(np.array(order) + k)
    return TriangleMesh(np.concatenate(positions), np.concatenate(normals), np.concatenate(triangles))


def rotation_matrix(w: float, x: float, y: float, z: float) -> np.ndarray:
    n = np.sqrt(w * w + x * x + y * y + z * z) or 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def geometry_mesh(g: Geometry) -> TriangleMesh:
    """One shape, placed in its body's frame (its offset and rotation baked into the vertices)."""
    a = g.size[0]
    b = g.size[1] if len(g.size) > 1 else a  # missing sizes as the page reads them: [a, b = a, c = a]
    c = g.size[2] if len(g.size) > 2 else a
    mesh = {"sphere": lambda: sphere(a), "box": lambda: box(a, b, c),
            "capsule": lambda: capsule(a, b), "cylinder": lambda: cylinder(a, b)}[g.type]()
    rotation = rotation_matrix(*g.quaternion)
    return TriangleMesh(mesh.positions @ rotation.T + np.array(g.position), mesh.normals @ rotation.T,
                        mesh.triangles)

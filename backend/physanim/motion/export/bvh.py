"""BVH (Biovision Hierarchy): the model's tree as a skeleton, the motion as one frame per sample.

The skeleton (`skeleton`): one BVH joint per model body that moves against its parent, named by its
model joint; a welded (fixed-joint) body is merged into the segment it hangs from, its children
re-hung there with the placements composed. OFFSET is the joint's placement in its parent body's frame
(`joint.position`, composed through welded bodies), so at zero coordinates the skeleton is the model's.
Channels by joint type:

- the root (whatever its joint: free, planar, or a fixed base's first hinge): `Xposition Yposition
  Zposition Zrotation Xrotation Yrotation`, the root body's world pose; OFFSET 0 0 0, so that readers
  that add the root's OFFSET and readers that do not agree;
- revolute: one channel, `Zrotation` (or X, Y) = the joint angle, when the axis is a body axis and the
  joint frame is not turned against the parent (every built-in hinge); otherwise the three rotation
  channels of the joint's local rotation;
- ball: the three rotation channels of its rotation;
- prismatic: `Xposition Yposition Zposition`, the displacement along the axis in the parent's frame
  (added to OFFSET), plus the three rotation channels when the joint frame is turned;
- a planar or free joint below the root: position and the three rotation channels.

Rotation channels are ZXY (physanim/motion/euler.py says why), in degrees; lengths in metres, y up.
Each frame's rotation is the body's rotation in its parent segment's frame, from physanim's kinematics
(`body_poses`), so BVH's rotation is the joint's rotation (with the joint frame's own turn).
Frame Time is the sample interval. Samples that are not evenly spaced are resampled onto an even grid
(the median interval, fitted to span the motion exactly) by linear interpolation of the coordinates,
quaternions renormalized.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from physanim.dynamics.api import body_poses
from physanim.dynamics.figure import Figure
from physanim.models.schema import Model
from physanim.motion.document import Motion
from physanim.motion.euler import quaternion_matrices, zxy_angles
from physanim.motion.export import Format, NotExportable

POSITION = ("Xposition", "Yposition", "Zposition")
ROTATION = ("Zrotation", "Xrotation", "Yrotation")  # R = Rz Rx Ry
EVEN = 1e-6  # relative spread of the sample intervals below which the samples count as evenly spaced


@dataclass(frozen=True)
class Segment:
    """A BVH joint: a model body that moves against its parent segment, with the welded bodies merged in."""

    name: str  # the model joint's name
    body: str
    joint_type: str
    parent: int | None  # index of the parent segment in the skeleton
    offset: np.ndarray  # (3,) the joint's origin in the parent segment's frame (m)
    turn: np.ndarray  # (3, 3) the joint frame's fixed rotation in the parent segment's frame
    channels: tuple[str, ...]
    end: np.ndarray | None  # a leaf's End Site in its own frame (m)
    sign: float = 1.0  # a one-channel hinge: channel = sign * angle (an axis along -x, -y or -z)


def skeleton(model: Model) -> list[Segment]:
    """The segments in tree order (a parent before its children), the root first."""
    roots = [b.name for b in model.bodies if b.parent is None]
    if len(roots) > 1:
        raise NotExportable(f"model {model.name} has {len(roots)} bodies on the world ({', '.join(roots)}); "
                            "a BVH skeleton has one root")
    placement: dict[str, tuple[np.ndarray, np.ndarray, str | None]] = {}  # body -> (p, R, its segment's body)
    segments: list[Segment] = []
    index: dict[str, int] = {}
    for body in model.bodies:  # a model lists a parent before its children (checks.py)
        joint = body.joint
        p, R = np.array(joint.position), quaternion_matrices(np.array([joint.quaternion]))[0]
        owner = body.parent
        if owner is not None and owner not in index:  # the parent is welded: compose through it
            p_w, R_w, owner = placement[owner]
            p, R = p_w + R_w @ p, R_w @ R
        if joint.type == "fixed" and body.parent is not None:
            placement[body.name] = (p, R, owner)
            continue
        placement[body.name] = (np.zeros(3), np.eye(3), body.name)
        index[body.name] = len(segments)
        channels, sign = _channels(joint.type, R, np.array(joint.axis), root=owner is None)
        segments.append(Segment(body.joint_name, body.name, joint.type, None if owner is None else index[owner],
                                np.zeros(3) if owner is None else p, R, channels, None, sign))
    return [_with_end(s, model, placement, segments) for s in segments]


def _channels(joint_type: str, turn: np.ndarray, axis: np.ndarray, root: bool) -> tuple[tuple[str, ...], float]:
    turned = not np.allclose(turn, np.eye(3), atol=1e-12)
    if root or joint_type in ("planar", "free"):
        return POSITION + ROTATION, 1.0
    if joint_type == "revolute":
        k = int(np.argmax(np.abs(axis)))
        if not turned and abs(abs(axis[k]) - 1.0) < 1e-12:
            return (f"{'XYZ'[k]}rotation",), float(np.sign(axis[k]))
        return ROTATION, 1.0
    if joint_type == "prismatic":
        return POSITION + (ROTATION if turned else ()), 1.0
    return ROTATION, 1.0  # ball


def _with_end(segment: Segment, model: Model, placement: dict[str, tuple[np.ndarray, np.ndarray, str | None]],
              segments: list[Segment]) -> Segment:
    """A leaf's End Site: its farthest welded body, else its farthest contact point, else its centre of mass."""
    if any(s.parent is not None and segments[s.parent] is segment for s in segments):
        return segment
    welded = [p for p, _, owner in placement.values() if owner == segment.body and np.any(p)]
    body = model.body(segment.body)
    points = welded or [np.array(c.position) for c in body.contacts] or [np.array(body.com)]
    end = max(points, key=lambda p: float(np.linalg.norm(p)))
    return replace(segment, end=end)


def frames(segments: list[Segment], figure: Figure, q: np.ndarray) -> np.ndarray:
    """(N, channels) the channel values of every sample, in the order of `hierarchy`."""
    poses = body_poses(figure, q)
    position = {s.body: poses[s.body][0] for s in segments}
    rotation = {s.body: quaternion_matrices(poses[s.body][1]) for s in segments}
    columns = []
    for s in segments:
        if s.parent is None:
            p, R = position[s.body], rotation[s.body]
        else:
            up = segments[s.parent].body
            R_up = np.swapaxes(rotation[up], 1, 2)
            p = np.einsum("nij,nj->ni", R_up, position[s.body] - position[up]) - s.offset
            R = R_up @ rotation[s.body]
        if len(s.channels) == 1:  # a hinge about a body axis: the coordinate itself, every turn kept
            columns.append(s.sign * q[:, figure.coordinates.index(s.name)][:, None])
            continue
        if s.channels[0] == POSITION[0]:
            columns.append(p)
        if s.channels[-1] == ROTATION[-1]:
            columns.append(zxy_angles(R))
    values = np.hstack(columns)
    is_rotation = np.concatenate([[c.endswith("rotation") for c in s.channels] for s in segments])
    values[:, is_rotation] = np.degrees(values[:, is_rotation])
    return values


def even_samples(times: np.ndarray, q: np.ndarray, figure: Figure) -> tuple[float, np.ndarray]:
    """(Frame Time, q at evenly spaced times): the samples themselves when evenly spaced, else q interpolated
    linearly onto a grid at the median interval, fitted to span the motion exactly."""
    if len(times) < 2:
        return 1.0, q  # one frame: any Frame Time holds it
    steps = np.diff(times)
    if np.ptp(steps) <= EVEN * np.mean(steps):
        return float(np.mean(steps)), q
    n = int(round((times[-1] - times[0]) / np.median(steps))) + 1
    grid = np.linspace(times[0], times[-1], n)
    even = np.column_stack([np.interp(grid, times, q[:, k]) for k in range(q.shape[1])])
    return float(grid[1] - grid[0]), figure.normalized(even)


def hierarchy(segments: list[Segment]) -> list[str]:
    lines: list[str] = []

    def segment(k: int, depth: int) -> None:
        s, pad = segments[k], "  " * depth
        lines.append(f"{pad}{'ROOT' if s.parent is None else 'JOINT'} {s.name}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}  OFFSET {_numbers(s.offset, '.9g')}")
        lines.append(f"{pad}  CHANNELS {len(s.channels)} {' '.join(s.channels)}")
        for child in (c for c, t in enumerate(segments) if t.parent == k):
            segment(child, depth + 1)
        if s.end is not None:
            lines.extend([f"{pad}  End Site", f"{pad}  {{", f"{pad}    OFFSET {_numbers(s.end, '.9g')}", f"{pad}  }}"])
        lines.append(f"{pad}}}")

    segment(0, 0)
    return lines


def _numbers(values: np.ndarray, form: str) -> str:
    return " ".join(format(float(v), form) for v in values)


def write(motion: Motion, model: Model | None) -> bytes:
    """The Motion as BVH text: the model's skeleton, one frame per (evenly spaced) sample."""
    if model is None:
        raise NotExportable(f"a {motion.kind} motion has no skeleton: its task gives no articulated model")
    missing = [n for n in model.coordinate_names() if n not in motion.coordinates]
    if missing:
        raise NotExportable(f"the motion lacks the coordinates {', '.join(missing)} of model {model.name}")
    figure = Figure.of(model)
    segments = skeleton(model)
    q = np.column_stack([motion.coordinates[n] for n in figure.coordinates]) if figure.nq else None
    if q is None or not motion.times:
        raise NotExportable(f"the motion of model {model.name} has no samples or no coordinates to animate")
    frame_time, q = even_samples(np.asarray(motion.times), q, figure)
    values = frames(segments, figure, q)
    lines = ["HIERARCHY", *hierarchy(segments), "MOTION", f"Frames: {len(values)}", f"Frame Time: {frame_time:.9g}"]
    # in full precision (the shortest text that reads back to the same double): an importer that differentiates
    # the frames twice (inverse dynamics) would turn a rounding in the 12th digit into forces of 1e-5 N
    lines += [" ".join(map(repr, row)) for row in values.tolist()]
    return ("\n".join(lines) + "\n").encode()


FORMAT = Format(name="bvh", suffix=".bvh", media_type="application/x-bvh", write=write)

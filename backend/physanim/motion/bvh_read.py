"""BVH in: a clip read (`read_bvh`), then its joints' channels turned into a model's coordinates (`coordinates`).

The clip's skeleton must be the model's (as motion/export/bvh.py writes it): one BVH joint per moving
model joint, found by name or through a mapping {BVH joint: model joint}, hanging from the joint its
model joint hangs from. Extra BVH joints (fingers, say) are ignored. OFFSETs are not used: the model's
own placements hold. Each joint's local rotation is its rotation channels in the file's order; its
coordinates are then, by the model joint's type:

- revolute: the angle about the joint's axis (the rotation's component about it; exactly the channel
  when the BVH joint has one rotation channel about that axis);
- ball: the rotation as a quaternion; prismatic: the position channels along the axis;
- the root: its position (OFFSET plus position channels) and rotation are the root body's world pose:
  free takes both, planar takes x, y and the turn about z.

Lengths are multiplied by `scale` (metres per BVH unit). Frame k is at k * Frame Time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from physanim.models.schema import Model
from physanim.motion.euler import AXES, euler_matrices, matrix_quaternions
from physanim.motion.export import NotExportable
from physanim.motion.export.bvh import Segment, skeleton

CHANNELS = {f"{a}{kind}" for a in "XYZ" for kind in ("position", "rotation")}


class BvhError(ValueError):
    """What is wrong with a clip, and where: `part` is 'bvh' (the text) or 'mapping'."""

    def __init__(self, part: str, message: str):
        super().__init__(message)
        self.part = part


@dataclass(frozen=True)
class BvhJoint:
    name: str
    parent: int | None
    offset: np.ndarray  # (3,)
    channels: tuple[str, ...]
    first: int  # index of its first channel in a frame


@dataclass(frozen=True)
class Clip:
    joints: list[BvhJoint]
    frame_time: float
    frames: np.ndarray  # (N, channels)

    def values(self, joint: BvhJoint, kind: str) -> tuple[str, np.ndarray]:
        """(axes, (N, len(axes)) values) of the joint's `kind` ('position' or 'rotation') channels, file order."""
        picked = [(c[0], joint.first + k) for k, c in enumerate(joint.channels) if c.endswith(kind)]
        return "".join(a for a, _ in picked), self.frames[:, [k for _, k in picked]]


class _Tokens:
    def __init__(self, text: str):
        self.items = [(word, n) for n, line in enumerate(text.splitlines(), 1) for word in line.split()]
        self.at = 0

    def next(self, what: str) -> tuple[str, int]:
        if self.at >= len(self.items):
            raise BvhError("bvh", f"the text ends where {what} should follow")
        self.at += 1
        return self.items[self.at - 1]

    def expect(self, word: str) -> int:
        got, line = self.next(repr(word))
        if got != word:
            raise BvhError("bvh", f"line {line}: expected {word!r}, found {got!r}")
        return line

    def number(self, what: str) -> float:
        got, line = self.next(what)
        try:
            return float(got)
        except ValueError:
            raise BvhError("bvh", f"line {line}: {what} should be a number, found {got!r}") from None


def read_bvh(text: str) -> Clip:
    """The clip's hierarchy and frames; a BvhError says what is missing or malformed, with its line."""
    tokens = _Tokens(text)
    tokens.expect("HIERARCHY")
    tokens.expect("ROOT")
    joints: list[BvhJoint] = []
    _joint(tokens, joints, None)
    tokens.expect("MOTION")
    tokens.expect("Frames:")
    n = tokens.number("the number of frames")
    tokens.expect("Frame")
    tokens.expect("Time:")
    frame_time = tokens.number("the frame time")
    if n != int(n) or n < 1 or frame_time <= 0:
        raise BvhError("bvh", f"Frames: {n:g} and Frame Time: {frame_time:g}: give a positive whole number of "
                       "frames and a positive frame time (s)")
    width = sum(len(j.channels) for j in joints)
    rest = tokens.items[tokens.at:]
    rows: dict[int, list[str]] = {}
    for word, line in rest:
        rows.setdefault(line, []).append(word)
    if len(rows) != int(n):
        raise BvhError("bvh", f"'Frames: {int(n)}' but {len(rows)} lines of frame values follow")
    for k, (line, row) in enumerate(rows.items()):
        if len(row) != width:
            raise BvhError("bvh", f"frame {k} (line {line}) has {len(row)} values; the hierarchy's channels "
                           f"are {width}")
    try:
        frames = np.array(list(rows.values()), dtype=float).reshape(int(n), width)
    except ValueError:
        raise BvhError("bvh", "a frame value is not a number") from None
    if not np.all(np.isfinite(frames)):
        raise BvhError("bvh", "a frame value is not finite")
    return Clip(joints, frame_time, frames)


def _joint(tokens: _Tokens, joints: list[BvhJoint], parent: int | None) -> None:
    name, line = tokens.next("a joint's name")
    if any(j.name == name for j in joints):
        raise BvhError("bvh", f"line {line}: a second joint named {name!r}")
    tokens.expect("{")
    tokens.expect("OFFSET")
    offset = np.array([tokens.number(f"{name}'s OFFSET") for _ in range(3)])
    tokens.expect("CHANNELS")
    count = tokens.number(f"{name}'s number of channels")
    channels = []
    for _ in range(int(count)):
        word, line = tokens.next(f"{name}'s channels")
        if word not in CHANNELS:
            raise BvhError("bvh", f"line {line}: joint {name!r} says CHANNELS {int(count)} but lists "
                           f"{len(channels)} ({word!r} is not a channel: Xposition ... Zrotation)")
        channels.append(word)
    first = sum(len(j.channels) for j in joints)
    joints.append(BvhJoint(name, parent, offset, tuple(channels), first))
    me = len(joints) - 1
    while True:
        word, line = tokens.next(f"a JOINT, End Site or '}}' in {name!r}")
        if word == "}":
            return
        if word == "JOINT":
            _joint(tokens, joints, me)
        elif word == "End":
            tokens.expect("Site")
            tokens.expect("{")
            tokens.expect("OFFSET")
            for _ in range(3):
                tokens.number("an End Site's OFFSET")
            tokens.expect("}")
        else:
            raise BvhError("bvh", f"line {line}: expected JOINT, End Site or '}}' in {name!r}, found {word!r}")


def coordinates(clip: Clip, model: Model, mapping: dict[str, str], scale: float = 1.0
                ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(times, {coordinate name: values}) of the model's coordinates over the clip's frames."""
    try:
        segments = skeleton(model)
    except NotExportable as error:
        raise BvhError("bvh", str(error)) from None
    names = {j.name for j in clip.joints}
    unknown = [k for k in mapping if k not in names]
    moving = [s.name for s in segments]
    strangers = [v for v in mapping.values() if v not in moving]
    if unknown or strangers:
        said = [f"{', '.join(map(repr, unknown))} {'is' if len(unknown) == 1 else 'are'} not in the BVH "
                f"(its joints: {', '.join(j.name for j in clip.joints)})"] if unknown else []
        said += [f"{', '.join(map(repr, strangers))} {'is' if len(strangers) == 1 else 'are'} not a moving joint "
                 f"of model {model.name} (its joints: {', '.join(moving)})"] if strangers else []
        raise BvhError("mapping", "; ".join(said))
    found = {mapping.get(j.name, j.name): j for j in clip.joints}
    lacking = [name for name in moving if name not in found]
    if lacking:
        raise BvhError("bvh", f"the BVH has no joint for {', '.join(lacking)} of model {model.name}; name them "
                       "in `mapping` (BVH joint -> model joint) where they are called otherwise")
    out: dict[str, np.ndarray] = {}
    for s in segments:
        joint = found[s.name]
        up = None if joint.parent is None else mapping.get(clip.joints[joint.parent].name,
                                                            clip.joints[joint.parent].name)
        want = None if s.parent is None else segments[s.parent].name
        if up != want:
            raise BvhError("mapping", f"{s.name} hangs from {want or 'the world'} in model {model.name} but from "
                           f"{up or 'the world'} in the BVH")
        out |= _joint_coordinates(clip, joint, s, model, scale)
    return np.arange(len(clip.frames)) * clip.frame_time, out


def _joint_coordinates(clip: Clip, joint: BvhJoint, s: Segment, model: Model,
                       scale: float) -> dict[str, np.ndarray]:
    body = model.body(s.body).joint
    axis = np.array(body.axis)
    n = len(clip.frames)
    turns, angles = clip.values(joint, "rotation")
    slides, lengths = clip.values(joint, "position")
    needs_rotation = s.joint_type in ("revolute", "ball", "planar", "free")
    needs_position = s.joint_type in ("prismatic", "planar", "free")
    if needs_rotation and not turns:
        raise BvhError("bvh", f"joint {joint.name!r} has no rotation channels; the model's {s.joint_type} joint "
                       f"{s.name} turns")
    if needs_position and not slides:
        raise BvhError("bvh", f"joint {joint.name!r} has no position channels; the model's {s.joint_type} joint "
                       f"{s.name} moves along")
    R = euler_matrices(turns, np.radians(angles)) if turns else np.tile(np.eye(3), (n, 1, 1))
    p = np.zeros((n, 3))
    for k, a in enumerate(slides):
        p[:, AXES[a]] = lengths[:, k]
    p = scale * (p + joint.offset if s.parent is None else p)  # the root's OFFSET places it; others' the model
    local = np.swapaxes(s.turn, 0, 1) @ R  # the joint's own rotation, its frame's fixed turn taken off
    name = s.name
    if s.joint_type == "revolute":
        k = int(np.argmax(np.abs(axis)))
        if turns == "XYZ"[k] and np.allclose(s.turn, np.eye(3)) and abs(abs(axis[k]) - 1.0) < 1e-12:
            return {name: np.sign(axis[k]) * np.radians(angles[:, 0])}  # the channel is the angle: every turn kept
        quat = matrix_quaternions(local)
        return {name: np.unwrap(2.0 * np.arctan2(quat[:, 1:] @ axis, quat[:, 0]))}
    if s.joint_type == "ball":
        return dict(zip((f"{name}_q{a}" for a in "wxyz"), matrix_quaternions(local).T, strict=True))
    if s.joint_type == "prismatic":
        origin = np.array(body.position) if s.parent is None else 0.0
        return {name: (p - origin) @ (s.turn @ axis)}
    shift = p @ s.turn  # a planar or free joint's translation, in its joint frame
    if s.joint_type == "planar":
        theta = np.unwrap(np.arctan2(local[:, 1, 0], local[:, 0, 0]))  # the turn about z; out-of-plane parts dropped
        return {f"{name}_x": shift[:, 0], f"{name}_y": shift[:, 1], f"{name}_theta": theta}
    if s.joint_type == "free":
        values = [*shift.T, *matrix_quaternions(local).T]
        return dict(zip((f"{name}_{a}" for a in ("x", "y", "z", "qw", "qx", "qy", "qz")), values, strict=True))
    return {}  # a welded root: nothing moves

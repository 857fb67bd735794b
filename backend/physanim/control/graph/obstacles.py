"""Boxes on the floor for a legged creature's locomotion: the collision check, the clearance, and the
hopper's leap over them (a sensor trigger).

The simulated ground is the plane y = 0 (its contact is compiled into the step), so a box is not a contact
surface: it is a volume that nothing of the figure may enter. After every segment of the run each body's
shapes (capsules and cylinders as segments with their radius, boxes as their edges, spheres as points with
their radius, every contact point as a point) are tested against each box, [x - w/2, x + w/2] x [0, h]; the
first step any of them is inside ends the run failed, saying what hit which box where and when. While any
part of the figure is over a box (within its x extent), the lowest point of it above the box's top is the
clearance, reported per box.

The leap (Leaper): at each touchdown the hopper knows its foothold f (the foot does not slide), and plans the
thrust of this stance from its own last hop, measured: the vertical speed it landed with v_td, the stroke of
the leg's last push delta (how far it was compressed), its forward speed and how its foot swung forward in
that flight (foot x - liftoff x - xdot s against time s since lift-off). From physics: the extra thrust dF
pushes over the stroke, so the lift-off speed is v'^2 = v_td^2 + 2 dF share delta / m, `share` the part of
the compression the push works over, measured (skills.LEGGED; the nominal thrust makes up the hop's losses,
so at it v' = v_td), the flight is ballistic, T = 2 v' / g, and the foot rises
y(s) = v' s - g s^2 / 2 while it moves x(s) = f + xdot s + swing(s). A leap clears a box if the foot is at
least GAP above its top wherever it is over it (x within the box, widened by the leg's radius), the leg
slanting up from the foothold passes over the near edge at take-off, and it lands GAP past the far edge.
The plan looks up to PLAN_HOPS hops ahead over a grid of thrusts from 0 to the leg actuator's limit: the
nominal thrust if from where that lands the box can still be crossed, else the smallest thrust that leaps
it now, else an approach hop (shorter or longer) from whose landing it can; it is made again at every
touchdown, so the approach's errors are corrected on the way. Nothing in it is tuned to a box.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from physanim.control.graph.scenario import GraphScenario, parameter_vector
from physanim.control.graph.skills import Leap
from physanim.dynamics.figure import Figure

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)
GAP = 0.04  # m: what the leap plans to clear a box by, foot to top (the lower leg's radius is 0.02)
PLAN_HOPS = 4  # hops the leap looks ahead
SPEED_DOUBT = 0.15  # a leap must clear with its foot going this share slower or faster than in the last flight
LANDING_DOUBT = 0.04  # m: an approach hop lands within this of where it is aimed (measured: 1-5 cm)
ENOUGH = 0.03  # m: a plan's clearance beyond GAP counts up to this much (more thrust for more is not sought)
SENSE_RANGE = 3.0  # m: a box nearer than this (from the foot to its near edge) is seen; the plan starts then
THRUST_GRID = 16  # thrusts tried per hop, from 0 to the actuator's limit
REACH_SLACK = 0.5  # m: beyond a neutral pose's extent, what joints can stretch a figure by
CHUNK_S = 0.01  # s: near a box the run is stepped in pieces this long, so a touchdown is seen at once


class Obstacle(BaseModel):
    """A box on the floor, across the creature's plane: nothing of it may enter the box."""

    model_config = _STRICT
    x: float = Field(ge=-100.0, le=100.0, description="the box's centre on the floor (m)")
    width: float = Field(default=0.2, gt=0.0, le=2.0, description="its extent along x (m)")
    height: float = Field(gt=0.0, le=1.0, description="its height (m)")

    @property
    def near(self) -> float:
        return self.x - self.width / 2

    @property
    def far(self) -> float:
        return self.x + self.width / 2


def describe(k: int, box: Obstacle) -> str:
    return f"obstacle {k} (x = {box.x:.2f} m, {box.width:.2f} m wide, {box.height:.2f} m tall)"


# --- the figure's shapes against a box -----------------------------------------------------------------------


@dataclass(frozen=True)
class Shape:
    name: str  # what hit: a body or a contact point
    body: int  # index of its body in the kinematics
    a: tuple[float, float, float]  # the segment's ends in the body frame (a point: a == b)
    b: tuple[float, float, float]
    radius: float


def _rotate(quaternion: Sequence[float], p: np.ndarray) -> np.ndarray:
    w, x, y, z = quaternion
    u = np.array([x, y, z])
    return p + 2.0 * np.cross(u, np.cross(u, p) + w * p)


def figure_shapes(figure: Figure) -> list[Shape]:
    """Every body's shapes as segments with a radius in its frame, and the contact points."""
    out: list[Shape] = []
    for k, body in enumerate(figure.model.bodies):
        for g in body.geometry:
            centre = np.array(g.position, dtype=float)
            if g.type in ("capsule", "cylinder"):
                half = _rotate(g.quaternion, np.array([0.0, g.size[1] / 2, 0.0]))
                out.append(Shape(body.name, k, tuple(centre - half), tuple(centre + half), g.size[0]))
            elif g.type == "sphere":
                out.append(Shape(body.name, k, tuple(centre), tuple(centre), g.size[0]))
            else:  # a box: its edges in the plane of the figure (its z extent does not matter)
                sx, sy = g.size[0] / 2, g.size[1] / 2
                corners = [centre + _rotate(g.quaternion, np.array([cx, cy, 0.0]))
                           for cx, cy in ((-sx, -sy), (sx, -sy), (sx, sy), (-sx, sy))]
                out += [Shape(body.name, k, tuple(corners[j]), tuple(corners[(j + 1) % 4]), 0.0) for j in range(4)]
        for c in body.contacts:
            out.append(Shape(c.name, k, tuple(c.position), tuple(c.position), 0.0))
    return out


def shape_ends(figure: Figure, shapes: list[Shape], q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World x-y of each shape's two ends at each sample of q (N, nq): two arrays (N, n_shapes, 2)."""
    pos, rot = (np.array(m) for m in figure.kinematics_function().map(len(q))(q.T))
    pos = pos.reshape(3, -1, len(q), order="F")  # (3, bodies, N)
    rot = rot.reshape(9, -1, len(q), order="F")
    ends = []
    for which in ("a", "b"):
        cols = []
        for s in shapes:
            R = rot[:, s.body, :].reshape(3, 3, -1)  # row-major rows
            p = np.einsum("ijn,j->in", R, np.array(getattr(s, which))) + pos[:, s.body, :]
            cols.append(p[:2].T)
        ends.append(np.stack(cols, axis=1))
    return ends[0], ends[1]


def _point_box_distance(p: np.ndarray, box: Obstacle) -> np.ndarray:
    dx = np.maximum(np.maximum(box.near - p[..., 0], p[..., 0] - box.far), 0.0)
    dy = np.maximum(p[..., 1] - box.height, 0.0)  # the box reaches down into the floor
    return np.hypot(dx, dy)


def segment_box_distance(a: np.ndarray, b: np.ndarray, box: Obstacle, samples: int = 33) -> np.ndarray:
    """Distance (m) from each segment a-b (..., 2) to the box, 0 where they cross; along the segment at
    `samples` points and exactly at the box's top corners."""
    t = np.linspace(0.0, 1.0, samples)
    pts = a[..., None, :] + (b - a)[..., None, :] * t[:, None]
    d = _point_box_distance(pts, box).min(axis=-1)
    ab = b - a
    length2 = np.maximum((ab ** 2).sum(-1), 1e-18)
    for corner in ((box.near, box.height), (box.far, box.height)):
        c = np.array(corner)
        s = np.clip(((c - a) * ab).sum(-1) / length2, 0.0, 1.0)
        closest = a + ab * s[..., None]
        d = np.minimum(d, np.where(_point_box_distance(closest, box) == 0.0, 0.0, np.hypot(*(closest - c).T).T))
    return d


def lowest_over(a: np.ndarray, b: np.ndarray, radius: np.ndarray, box: Obstacle) -> np.ndarray:
    """The lowest height (m) of each segment's part within the box's x extent, less its radius; +inf where
    no part of it is over the box. (A part over the box lower than its top by less than its radius is inside:
    a negative clearance is a collision.)"""
    x0, x1 = a[..., 0], b[..., 0]
    dx = np.where(np.abs(x1 - x0) < 1e-12, 1e-12, x1 - x0)
    lo = np.clip((box.near - x0) / dx, 0.0, 1.0)
    hi = np.clip((box.far - x0) / dx, 0.0, 1.0)
    t0, t1 = np.minimum(lo, hi), np.maximum(lo, hi)
    inside = (np.maximum(x0, x1) >= box.near) & (np.minimum(x0, x1) <= box.far)
    y = np.minimum(a[..., 1] + (b[..., 1] - a[..., 1]) * t0, a[..., 1] + (b[..., 1] - a[..., 1]) * t1) - radius
    return np.where(inside, y, np.inf)


class BoxCheck:
    """The figure against the boxes: the first collision and the clearance over each."""

    def __init__(self, figure: Figure, obstacles: Sequence[Obstacle]):
        self.figure, self.obstacles = figure, list(obstacles)
        self.shapes = figure_shapes(figure)
        self.radius = np.array([s.radius for s in self.shapes])
        # how far from its root any shape can be (m): a figure whose root is further from every box is not
        # tested (the neutral pose's farthest point, with every joint's range of play as slack)
        a, b = shape_ends(figure, self.shapes, figure.neutral_configuration()[None, :])
        root = np.zeros(2)
        self.root_x = figure.coordinates.index("base_x") if "base_x" in figure.coordinates else 0
        self.reach = float(np.hypot(*(np.r_[a[0], b[0]] - root).T).max() + self.radius.max() + REACH_SLACK)

    def collision(self, q: np.ndarray, t0: float, dt: float) -> str | None:
        """Words for the first sample of q (rows at t0, t0 + dt, ...) where a shape is inside a box, or None."""
        if not self.obstacles or not len(q):
            return None
        x = q[:, self.root_x]
        if all(np.abs(x - box.x).min() > self.reach + box.width / 2 for box in self.obstacles):
            return None
        a, b = shape_ends(self.figure, self.shapes, q)
        for k, box in enumerate(self.obstacles, start=1):
            inside = segment_box_distance(a, b, box) < np.maximum(self.radius, 1e-9)  # an edge touching it too
            if inside.any():
                n, j = (int(i) for i in np.argwhere(inside)[0])
                t = np.linspace(0.0, 1.0, 33)[:, None]
                pts = a[n, j] + (b[n, j] - a[n, j]) * t
                p = pts[int(np.argmin(_point_box_distance(pts, box)))]
                return (f"the {self.shapes[j].name} hit {describe(k, box)} at x = {p[0]:.2f} m, y = {p[1]:.2f} m "
                        f"at t = {t0 + n * dt:.2f} s")
        return None

    def clearances(self, q: np.ndarray) -> list[float | None]:
        """For each box, the lowest point of the figure above its top while over it (m); None if never over."""
        if not self.obstacles or not len(q):
            return [None] * len(self.obstacles)
        a, b = shape_ends(self.figure, self.shapes, q)
        out: list[float | None] = []
        for box in self.obstacles:
            low = lowest_over(a, b, self.radius, box).min()
            out.append(float(low - box.height) if np.isfinite(low) else None)
        return out


# --- the leap ---------------------------------------------------------------------------------------------


@dataclass
class Hop:
    """What the hopper measured of its last hop."""

    vx: float = 0.0  # forward speed in flight (m/s)
    v_td: float = 0.0  # vertical speed it landed with (m/s, positive down)
    stroke: float = 0.0  # how far the leg was compressed at the push (m)
    lean: float = 0.0  # hip ahead of the foot over hip height at lift-off (the leg's slope)
    swing_s: np.ndarray = field(default_factory=lambda: np.zeros(1))  # time since lift-off (s)
    swing_x: np.ndarray = field(default_factory=lambda: np.zeros(1))  # foot x - lift-off x - vx s (m), forward
    complete: bool = False


class Leaper:
    """The hopper's sensor trigger: the thrust of each stance near a box, planned at its touchdown."""

    def __init__(self, scenario: GraphScenario, obstacles: Sequence[Obstacle], leap: Leap, *,
                 flight: str = "flight",
                 leg: str = "leg", thrust: str = "thrust", actuator: str = "leg_thrust", foot: str = "foot"):
        model = scenario.model
        self.figure = Figure.of(model)
        self.obstacles = list(obstacles)
        self.dt, self.nq, self.nv = scenario.dt, model.nq, model.nv
        names = model.coordinate_names()
        self.ix, self.iy, self.ileg = names.index("base_x"), names.index("base_y"), names.index(leg)
        self.flight = scenario.graph.state_index(flight)
        self.thrust_name, self.share, self.hardest, self.sink = thrust, leap.share, leap.hardest, leap.sink
        pnames, values = parameter_vector(scenario)
        self.nominal = float(values[list(pnames).index(thrust)])
        self.limit = float(next(a.upper for a in model.actuators if a.name == actuator))
        self.mass = self.figure.total_mass
        self.g = -float(model.gravity[1])
        self.foot = self.figure.contacts.index(foot)
        body = self.figure.contact_body[foot]  # how thick the shape at the foot is (the lower leg: 0.02 m)
        shapes = figure_shapes(self.figure)
        self.foot_radius = max([s.radius for s in shapes if s.name == body], default=0.0)
        # the root body's extent in its frame: how far it reaches behind the hip, how far below it
        root = [p for s in shapes if s.body == 0 for p in (s.a, s.b)]
        self.body_behind = max(abs(p[0]) for p in root) if root else 0.0
        self.body_below = max(-p[1] for p in root) if root else 0.0
        self.grid = np.unique(np.r_[np.linspace(0.0, self.limit, THRUST_GRID), self.nominal])
        self.hop = Hop()
        self.planned: float | None = None  # this stance's thrust
        self.leaps = 0  # stances given more than the nominal thrust to cross a box
        self.hops = 0  # lift-offs
        self._flight: list[np.ndarray] = []  # states of the flight under way
        self._stance: list[np.ndarray] = []
        self._was_flight = True
        self.direction = 1.0
        self.cruise: float | None = None  # lift-off speed before the leap's hops (m/s), while settling

    # sensing ------------------------------------------------------------------------------------------------

    def _foot_x(self, Z: np.ndarray) -> np.ndarray:
        P = np.array(self.figure.contact_function().map(len(Z))(Z[:, :self.nq].T, np.zeros((self.nv, len(Z))))[0])
        return P.reshape(3, -1, len(Z), order="F")[0, self.foot]

    def see(self, Z: np.ndarray) -> None:
        """The states of the steps just taken (rows after the last seen): measures each hop as it ends."""
        for z in Z:
            in_flight = int(round(z[self.nq + self.nv])) == self.flight
            if in_flight and not self._was_flight:  # lift-off
                self.hops += 1
                self._end_stance()
                self._flight = []
                self.planned = None
            elif not in_flight and self._was_flight:  # touchdown
                self._end_flight(z)
                self._stance = []
            (self._flight if in_flight else self._stance).append(z)
            self._was_flight = in_flight

    def _end_stance(self) -> None:
        if self._stance:
            S = np.array(self._stance)
            self.hop.stroke = float(max(0.0, -S[:, self.ileg].min()))
            last = S[-1]
            foot = self._foot_x(last[None, :])[0]
            self.hop.lean = float(abs(last[self.ix] - foot) / max(last[self.iy], 0.1))

    def _end_flight(self, touchdown: np.ndarray) -> None:
        if len(self._flight) < 5 or self.hops == 0:
            return
        F = np.array(self._flight + [touchdown])
        vx = float(np.mean(F[:, self.nq + self.ix]))
        direction = 1.0 if vx >= 0 else -1.0
        fx = self._foot_x(F)
        s = np.arange(len(F)) * self.dt
        self.hop = Hop(vx=abs(vx), v_td=float(max(0.0, -touchdown[self.nq + self.iy])), stroke=self.hop.stroke,
                       lean=self.hop.lean, swing_s=s, swing_x=direction * (fx - fx[0]) - abs(vx) * s,
                       complete=self.hop.stroke > 0)
        self.direction = direction

    # planning -----------------------------------------------------------------------------------------------

    def numbers(self, state: np.ndarray) -> dict[str, float]:
        """The thrust for the stance under way (planned at its touchdown), else nothing."""
        in_flight = int(round(state[self.nq + self.nv])) == self.flight
        if in_flight:
            return {}
        if self.planned is None:
            self.planned = self._plan(float(self._foot_x(state[None, :])[0]))
            if self.planned > self.nominal + 1e-9:
                self.leaps += 1
        return {self.thrust_name: self.planned}

    def near(self, x: float) -> bool:
        """A box within the sensing range of x (either way), or its hops are still settling after a leap:
        each touchdown is to be seen."""
        return self.cruise is not None or any(b.near - SENSE_RANGE <= x <= b.far + SENSE_RANGE for b in self.obstacles)

    def _paths(self, f: float, v_td: float, slower: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The foot's flight from foothold f (forward coordinate) with each thrust of the grid, going `slower`
        (a share) than the last flight: x(s) and y(s) (thrusts x samples), and the lift-off vertical speeds."""
        h = self.hop
        v2 = v_td ** 2 + 2.0 * (self.grid - self.nominal) * self.share * h.stroke / self.mass
        v = np.sqrt(np.maximum(v2, 0.04))
        s = (2.0 * v / self.g)[:, None] * np.linspace(0.0, 1.0, 48)
        x = f + (1.0 - slower) * (h.vx * s + np.interp(s, h.swing_s, h.swing_x))
        return x, v[:, None] * s - 0.5 * self.g * s ** 2, v

    def _clears(self, f: float, x: np.ndarray, y: np.ndarray, near: float, far: float, height: float) -> np.ndarray:
        """By how much (m) each flight from foothold f clears the box beyond GAP; negative: it does not."""
        over = (x >= near - self.foot_radius) & (x <= far + self.foot_radius)
        above = np.where(over, y - height, np.inf).min(axis=1) - GAP
        lean = max(self.hop.lean, 1e-3)
        takeoff = (near - f) / lean - height - GAP  # the leg slanting up from the foothold over the near edge
        landing = (x[:, -1] - far) / lean - height - GAP  # and down to the landing, over the far edge
        margin = np.minimum(np.minimum(above, takeoff), landing)
        # the body sinks as it lands (to sink[0] - sink[1] v', measured): if that is below the box's top, the
        # body's rear end must be past the far edge by then (the hip is over the foot at the bottom)
        v = np.sqrt(2.0 * self.g * np.maximum(y.max(axis=1), 0.0))  # the lift-off speed, from the apex
        low = self.sink[0] - self.sink[1] * v - self.body_below
        behind = x[:, -1] - self.body_behind - far - GAP
        margin = np.where(low < height + GAP, np.minimum(margin, behind), margin)
        return np.where((f > near - GAP) | (x[:, -1] <= far), -1.0, margin)

    def _value(self, f: float, v_td: float, box: tuple[float, float, float], depth: int) -> np.ndarray:
        """For each thrust of the grid, this hop's worth from foothold f: a leap's clearance beyond GAP
        (capped at ENOUGH), or, for a hop that lands short of the box (with room for the leg), the worst over
        its landing give or take LANDING_DOUBT of the best worth from there (depth - 1 hops more); -inf where
        neither."""
        key = (round(f, 2), round(v_td, 1), box, depth)
        if key in self._memo:
            return self._memo[key]
        x, y, v = self._paths(f, v_td)
        margin = self._clears(f, x, y, *box)
        for doubt in (SPEED_DOUBT, -SPEED_DOUBT):  # its foot going slower or faster than in the last flight
            other = self._paths(f, v_td, doubt)
            margin = np.minimum(margin, self._clears(f, other[0], other[1], *box))
        margin = np.where(v <= self.hardest, margin, -1.0)  # a landing harder than it takes is a fall
        out = np.where(margin >= 0, np.minimum(margin, ENOUGH), -np.inf)
        if depth > 1:
            # an approach hop stretches (a weaker push lowers the hops that follow, and the leap with them)
            for j in np.flatnonzero((margin < 0) & (x[:, -1] + LANDING_DOUBT < box[0] - GAP)
                                    & (self.grid >= self.nominal) & (v <= self.hardest)):
                land = float(x[j, -1])
                if box[0] - land > (depth - 1) * (land - f):  # still further than the hops left: later
                    out[j] = ENOUGH
                else:
                    out[j] = min(self._value(land + d, float(v[j]), box, depth - 1).max()
                                 for d in (-LANDING_DOUBT, 0.0, LANDING_DOUBT))
        self._memo[key] = out
        return out

    def _plan(self, foothold: float) -> float:
        h = self.hop
        if not h.complete or h.vx < 0.1:
            return self.nominal
        f = self.direction * foothold
        boxes = sorted((min(self.direction * b.near, self.direction * b.far),
                        max(self.direction * b.near, self.direction * b.far), b.height) for b in self.obstacles)
        ahead = [b for b in boxes if b[1] > f and b[0] - f < SENSE_RANGE]
        if not ahead:
            return self._settle()
        self._memo: dict[tuple, np.ndarray] = {}
        worth = self._value(f, h.v_td, ahead[0], PLAN_HOPS)
        best = worth.max()
        if not np.isfinite(best):  # the box is further than PLAN_HOPS hops, or out of reach
            return self.nominal
        good = self.grid[worth >= best - 1e-6]
        thrust = float(good[np.argmin(np.abs(good - self.nominal))])
        if self.cruise is None and thrust != self.nominal:
            self.cruise = h.v_td  # the hop's height before the first change
        return thrust

    def _settle(self) -> float:
        """Past the boxes: the thrust that brings the lift-off speed back to the cruise's, v'^2 = cruise^2
        (a leap's landing hops on high, and a high hop at rest tips it over)."""
        h = self.hop
        if self.cruise is None or h.v_td <= self.cruise:
            return self.nominal
        thrust = self.nominal + self.mass * (self.cruise ** 2 - h.v_td ** 2) / (2.0 * self.share * h.stroke)
        if thrust >= self.nominal - 1e-9:
            self.cruise = None
        return float(np.clip(thrust, 0.0, self.nominal))


def leap_reach(scenario: GraphScenario, leap: Leap, *, thrust: str = "thrust", actuator: str = "leg_thrust") -> float:
    """The highest the foot rises (m) leaping with the thrust at the leg actuator's limit from its cruise at the
    top speed: the ballistic (liftoff^2 + 2 (limit - nominal) share compression / m) / 2g."""
    share, liftoff, compression = leap.share, leap.liftoff, leap.compression
    names, values = parameter_vector(scenario)
    nominal = float(values[list(names).index(thrust)])
    limit = float(next(a.upper for a in scenario.model.actuators if a.name == actuator))
    g = -float(scenario.model.gravity[1])
    mass = Figure.of(scenario.model).total_mass
    return (liftoff ** 2 + 2.0 * (limit - nominal) * share * compression / mass) / (2.0 * g)

// The control points of a control-point (B-spline) spacetime Motion (`motion.control_points`), as
// the coordinate plot shows them, and the spec edit a dragged one makes: a keyframe, i.e. a `pose`
// constraint asking the curve to pass through the dropped value at that control point's time.
// (A control point itself is not on the curve; the solver decides where the control points go.)
// Pure: node's test runner checks it.

// A keyframe within half a millisecond of a control point's time is that control point's.
export const SAME_TIME = 5e-4;
const VALUE_DECIMALS = 4; // 0.1 mrad / 0.1 mm: readable specs, no visible snapping
const TIME_DECIMALS = 6;

const round = (v, d) => Number(v.toFixed(d));

// The coordinates that have control points (in the Motion's order); [] for other motions.
export function controlPointCoordinates(motion) {
  return Object.keys(motion?.control_points?.coordinates ?? {});
}

// [{index, time, value, phase}] of one coordinate's control points, in time order.
export function controlPoints(motion, coordinate) {
  const cp = motion?.control_points;
  const values = cp?.coordinates?.[coordinate];
  if (!values) return [];
  return values.map((value, index) => ({ index, time: cp.times[index], value, phase: cp.phase?.[index] ?? 0 }));
}

// [lo, hi] of the values, so the plot's axis can hold markers the curve does not reach.
export function valueExtent(points) {
  if (!points.length) return null;
  let lo = Infinity;
  let hi = -Infinity;
  for (const p of points) { lo = Math.min(lo, p.value); hi = Math.max(hi, p.value); }
  return [lo, hi];
}

export const keyframeName = (coordinate, t) => `keyframe ${coordinate} @ ${t.toFixed(3)}`;

// A constraint event's time in the motion (s), or null when the page cannot tell
// ("<phase>.start" needs the solved durations). `end`: the motion's last time.
export function eventTime(at, end) {
  if (typeof at === 'number') return at;
  if (at === 'start') return 0;
  if (at === 'end') return end;
  return null;
}

// The spec's constraints after a control point of `coordinate` at `time` was dropped at `value`:
// a pose constraint at that time that sets that coordinate gets the new value (the start or end
// pose too: the first and last control points of a clamped spline are the curve's ends);
// otherwise a keyframe is added. Returns {constraints, index, added}; the input is not touched.
export function keyframeEdit(constraints, { coordinate, time, value, end }) {
  const list = [...(constraints ?? [])];
  const v = round(value, VALUE_DECIMALS);
  const name = keyframeName(coordinate, time);
  const index = list.findIndex((c) => c?.type === 'pose' && (c.name === name
    || (c.q && coordinate in c.q && Math.abs((eventTime(c.at, end) ?? NaN) - time) < SAME_TIME)));
  if (index >= 0) {
    list[index] = { ...list[index], q: { ...list[index].q, [coordinate]: v } };
    return { constraints: list, index, added: false };
  }
  list.push({ type: 'pose', name, at: round(time, TIME_DECIMALS), q: { [coordinate]: v } });
  return { constraints: list, index: list.length - 1, added: true };
}

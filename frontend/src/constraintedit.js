// The constraints of a spec that has a `constraints` list (the spacetime kind, or any kind whose
// schema has one): the rows the constraints panel lists (name, type, time, what the last solve
// missed of each), and the new constraints it places, built from the kind's form model (the
// server's JSON schema) so every field written is one the schema declares. Pure: node's test
// runner checks it, and tests/browser/test_frontend_logic.py sends what it builds from the
// server's own schema to the server's validation.

import { defaultValue } from './schemaform.js';
import { sampleSeries } from './playback.js';
import { eventTime } from './controlpoints.js';

const VALUE_DECIMALS = 4; // 0.1 mrad / 0.1 mm, as the keyframes and handles write them
const TIME_DECIMALS = 6;
const MOVES = 1e-4; // m: an axis a point's track spans less than this along is held by the model already
const QUATERNION = /_q[wxyz]$/;

const round = (v, d) => Number(Number(v).toFixed(d));

// The form model's node of the spec's constraint list: {field, variants: Map(type -> object node)}
// when its items are a union of object shapes told apart by a tag (pydantic's discriminated
// union), else null (a kind without constraints).
export function constraintSchema(model) {
  const field = model?.fields?.find((f) => f.key === 'constraints' && f.type === 'array');
  const items = field?.items;
  if (items?.type !== 'variant') return null;
  return { field, tag: items.tag, variants: new Map(items.variants.map((v) => [v.value, v.node])) };
}

// Whether the schema offers a constraint of this type with these fields.
export function offers(schema, type, keys = []) {
  const node = schema?.variants.get(type);
  return Boolean(node) && keys.every((k) => node.fields.some((f) => f.key === k));
}

// A constraint object of `type` with `values`: refused (an Error naming the field) when the
// schema's shape of that type lacks one of the fields, completed with the schema's default for
// each required field not given. Only the fields given and the required ones are written.
export function buildConstraint(schema, type, values) {
  const node = schema?.variants.get(type);
  if (!node) throw new Error(`this kind has no ${type} constraint`);
  const out = { [schema.tag]: type };
  for (const [k, v] of Object.entries(values)) {
    if (!node.fields.some((f) => f.key === k)) throw new Error(`a ${type} constraint has no field ${k}`);
    out[k] = v;
  }
  for (const f of node.fields) if (f.required && !(f.key in out)) out[f.key] = defaultValue({ ...f, hasDefault: f.hasDefault });
  return out;
}

// The name the server gives a constraint's rows (Declared.label: its name, else its type).
export const labelOf = (c) => c?.name || c?.type || 'constraint';

// A name no other constraint of the list has: `base`, else `base 2`, `base 3`...
export function uniqueName(constraints, base) {
  const taken = new Set((constraints ?? []).map(labelOf));
  if (!taken.has(base)) return base;
  for (let k = 2; ; k++) if (!taken.has(`${base} ${k}`)) return `${base} ${k}`;
}

const num = (v) => (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : Number(v.toPrecision(3)).toString());

// The violated rows of one constraint: the server names each row by its constraint's label,
// then the row ("up q.hinge"), or the label alone.
export function violationsOf(c, violated) {
  const label = labelOf(c);
  return (violated ?? []).filter((v) => v?.name === label || String(v?.name ?? '').startsWith(`${label} `));
}

// "missed: up q.hinge by 0.31 at t = 2.000 s"
export function missedWords(rows) {
  if (!rows.length) return '';
  return `missed: ${rows.map((v) => `${v.name} by ${num(v.size)}${v.time == null ? '' : ` at t = ${v.time.toFixed(3)} s`}`).join(', ')}`;
}

// One row per constraint of the spec: {index, name, label, type, at, time, violated, missed}.
// name: the constraint's own, else its type and number among its type ("pose 2"); time: its
// event's time in s (null for constraints over the whole motion, or an event the page cannot
// date); missed: what the motion's violated constraints say of it, in words ('' when met).
export function constraintRows(spec, motion) {
  const list = Array.isArray(spec?.constraints) ? spec.constraints : [];
  const end = motion?.times?.at(-1) ?? totalDuration(spec);
  const count = new Map();
  return list.map((c, index) => {
    const type = c?.type ?? '?';
    count.set(type, (count.get(type) ?? 0) + 1);
    const rows = violationsOf(c, motion?.violated_constraints);
    return {
      index, type, label: labelOf(c), name: c?.name || `${type} ${count.get(type)}`,
      at: c?.at ?? null, time: c?.at == null ? null : eventTime(c.at, end), violated: rows.length > 0, missed: missedWords(rows),
    };
  });
}

// The spec's duration at the phases' nominal durations (s), or null.
function totalDuration(spec) {
  const phases = spec?.phases;
  if (!Array.isArray(phases) || !phases.length) return null;
  return phases.reduce((s, p) => s + nominal(p), 0);
}
const nominal = (p) => (typeof p.duration === 'number' ? p.duration : 0.5 * ((p.min_duration ?? 0) + (p.max_duration ?? 0)));

// The knot nearest to t at the phases' nominal durations (the server places a constraint timed in
// seconds there: Problem.node_at), so the constraint is met where it is asked; t itself when the
// spec has no phases.
export function snapToKnot(spec, t) {
  const phases = Array.isArray(spec?.phases) ? spec.phases : [];
  let best = null;
  let t0 = 0;
  phases.forEach((p, i) => {
    const d = nominal(p);
    const steps = Math.max(1, p.steps ?? 1);
    const h = d / steps;
    for (let k = 0; k < steps + (i === phases.length - 1 ? 1 : 0); k++) {
      const tk = t0 + k * h;
      if (best === null || Math.abs(tk - t) < Math.abs(best - t) - 1e-12) best = tk;
    }
    t0 += d;
  });
  return round(best ?? t, TIME_DECIMALS);
}

// The figure's coordinates at time t (the motion's, interpolated): {name: value}, rounded.
export function coordinatesAt(motion, t) {
  const out = {};
  for (const [name, series] of Object.entries(motion?.coordinates ?? {})) {
    const v = sampleSeries(motion.times, series, t);
    if (Number.isFinite(v)) out[name] = round(v, VALUE_DECIMALS);
  }
  return out;
}

// A pose constraint at time t holding the figure's pose there (every coordinate of the motion;
// a ball or free joint's quaternion too, so the pose is the whole configuration).
export function poseConstraint(schema, { spec, motion, time }) {
  const at = snapToKnot(spec, time);
  const q = coordinatesAt(motion, at);
  if (!Object.keys(q).length) throw new Error('no coordinates to pose: solve once first');
  return buildConstraint(schema, 'pose', { name: uniqueName(spec?.constraints, `pose @ ${at.toFixed(3)}`), at, q });
}

const rotate = ([w, x, y, z], [px, py, pz]) => {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const cx = y * pz - z * py; const cy = z * px - x * pz; const cz = x * py - y * px;
  return [px + 2 * (w * cx + y * cz - z * cy), py + 2 * (w * cy + z * cx - x * cz), pz + 2 * (w * cz + x * cy - y * cx)];
};

// The world positions over the motion of a point fixed in a body (offset in the body's frame).
export function pointTrack(motion, body, offset) {
  const track = motion?.bodies?.[body];
  if (!track?.position?.length) return [];
  return track.position.map((p, i) => {
    const r = track.quaternion?.[i] ? rotate(track.quaternion[i], offset) : offset;
    return [p[0] + r[0], p[1] + r[1], p[2] + r[2]];
  });
}

// The world axes along which a track moves (a planar figure's point never leaves its plane, and
// a target along an axis it cannot move on is a row the solver cannot use): all three when it
// does not move at all.
export function movingAxes(track) {
  const axes = ['x', 'y', 'z'].filter((_, a) => {
    let lo = Infinity;
    let hi = -Infinity;
    for (const p of track) { lo = Math.min(lo, p[a]); hi = Math.max(hi, p[a]); }
    return hi - lo > MOVES;
  });
  return axes.length ? axes : ['x', 'y', 'z'];
}

// A point target at time t: the point of `body` at `offset` (its frame, m) held where it is in
// the world now (`world`, m), on the axes the point moves along in the motion.
export function pointConstraint(schema, { spec, motion, time, body, offset, world }) {
  const at = snapToKnot(spec, time);
  const axes = movingAxes(pointTrack(motion, body, offset));
  const position = Object.fromEntries(axes.map((a) => [a, round(world['xyz'.indexOf(a)], VALUE_DECIMALS)]));
  return buildConstraint(schema, 'point', {
    name: uniqueName(spec?.constraints, `${body} @ ${at.toFixed(3)}`), body, point: offset.map((v) => round(v, VALUE_DECIMALS)), at, position,
  });
}

// An obstacle box on the floor centred at x (m), `width` long and `height` tall: the model's
// contact points pass over it (the schema's default points).
export function obstacleConstraint(schema, { spec, x, width = 0.2, height = 0.1 }) {
  const half = width / 2;
  return buildConstraint(schema, 'obstacle', {
    name: uniqueName(spec?.constraints, 'obstacle'), x_min: round(x - half, VALUE_DECIMALS), x_max: round(x + half, VALUE_DECIMALS), height: round(height, VALUE_DECIMALS),
  });
}

// The list with one more constraint / without the one at `index` (new lists; the input untouched).
export const withConstraint = (constraints, c) => [...(constraints ?? []), c];
export const withoutConstraint = (constraints, index) => (constraints ?? []).filter((_, i) => i !== index);

// The obstacles of a spec, as boxes to draw: [{index, x_min, x_max, height}].
export function obstacleBoxes(spec) {
  return (spec?.constraints ?? []).flatMap((c, index) => (c?.type === 'obstacle' && c.x_max > c.x_min
    ? [{ index, x_min: c.x_min, x_max: c.x_max, height: c.height ?? 0 }] : []));
}

// The coordinates a pose constraint's sliders offer first: its own, the quaternion parts left out.
export const poseCoordinateNames = (c) => Object.keys(c?.q ?? {}).filter((n) => !QUATERNION.test(n));

// The handle the server draws for constraint `index` (tasks/spacetime.py names it label_index).
export const handleName = (c, index) => `${labelOf(c)}_${index}`;

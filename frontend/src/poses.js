// Where a spec keeps keyframe poses (joint coordinates a motion must pass through), found from
// the kind's form model so the pose sliders work for any kind that has them. Pure. A pose is:
//   1. an object whose name says pose or keyframe, with number values by coordinate name
//      ("pose": {"knee": 0.4}; a dict, or fixed number fields);
//   2. in a list whose name says pose or keyframe, each item an object holding such an object
//      (its field named like pose, q, coordinates, angles or joints, else its first dict of
//      numbers) and optionally a time ("time", "t" or "at", s).
//   3. in a list of constraints told apart by a tag (the spacetime kind's `constraints`), each
//      item of the `pose` shape: its coordinate map `q`, at its event `at` (s, "start" or "end").
// Searched at the top of the spec and one object below it.

import { childNode, isNumeric } from './schemaform.js';
import { sampleSeries } from './playback.js';

const saysPose = (k) => /pose|keyframe/i.test(k);
const POSE_KEYS = /^(pose|q|coordinates|angles|joints|values)$/i;
const TIME_KEYS = ['time', 't', 'at'];
const join = (path, key) => (path === '' ? String(key) : `${path}.${key}`);
const QUATERNION = /_q[wxyz]$/; // a ball or free joint's quaternion: not a slider's business

// A coordinate map (schemaform's 'coords': a dict of numbers by coordinate name) is one too; one
// that also takes a list (q0) is an initial state, not a keyframe, as before.
const numbersObject = (n) => (n?.type === 'coords' && !n.acceptsList) || (n?.type === 'object' && (isNumeric(n.values) || (n.fields.length > 0 && n.fields.every(isNumeric))));

function poseOf(node, path, value, label, time = null, timePath = null) {
  return { label, path, node, time, timePath, keys: Object.keys(value ?? {}), fixed: (node.fields ?? []).filter(isNumeric).map((f) => f.key), open: isNumeric(node.values) };
}

// The pose-shaped items of a list of tagged constraints (3. above); the event "end" is kept as
// `event` and dated by poseValue, which knows the motion's end.
function taggedPoses(f, path, list) {
  const shape = f.items.variants.find((v) => v.value === 'pose')?.node;
  const q = shape?.fields.find((x) => x.key === 'q' && numbersObject(x));
  if (!q) return [];
  const at = shape.fields.find((x) => x.key === 'at');
  const out = [];
  list.forEach((it, i) => {
    if (it?.[f.items.tag] !== 'pose' || !it.q || typeof it.q !== 'object') return;
    const event = at ? it.at : undefined;
    const time = typeof event === 'number' ? event : event === 'start' ? 0 : null;
    const label = `${it.name || `pose ${i + 1}`}${event === undefined ? '' : ` at ${typeof event === 'number' ? `${event} s` : event}`}`;
    out.push({ ...poseOf(q, join(join(path, i), 'q'), it.q, label, time, at && typeof event === 'number' ? join(join(path, i), 'at') : null), event, coords: true });
  });
  return out;
}

// [{label, path, node, time, timePath, keys, fixed, open}] for every pose in the spec.
export function findPoses(model, spec) {
  if (!model || model.type !== 'object') return [];
  const out = [];
  const levels = [{ node: model, path: '', value: spec }];
  for (const f of model.fields) if (f.type === 'object' && spec?.[f.key] && !saysPose(f.key)) levels.push({ node: f, path: f.key, value: spec[f.key] });
  for (const { node, path, value } of levels) {
    for (const f of node.fields) {
      const p = join(path, f.key);
      const v = value?.[f.key];
      if (f.key === 'constraints' && f.type === 'array' && f.items?.type === 'variant' && Array.isArray(v)) { out.push(...taggedPoses(f, p, v)); continue; }
      if (!saysPose(f.key)) continue;
      if (numbersObject(f) && v && typeof v === 'object') out.push(poseOf(f, p, v, f.label));
      if (f.type === 'array' && f.items?.type === 'object' && Array.isArray(v)) {
        const item = f.items;
        const inner = item.fields.find((x) => numbersObject(x) && POSE_KEYS.test(x.key)) ?? item.fields.find(numbersObject);
        if (!inner) continue;
        const tk = TIME_KEYS.find((k) => item.fields.some((x) => x.key === k && isNumeric(x)));
        v.forEach((it, i) => {
          const time = tk && typeof it?.[tk] === 'number' ? it[tk] : null;
          const label = `${f.label} ${i + 1}${time === null ? '' : ` at ${time} s`}`;
          out.push(poseOf(inner, join(join(p, i), inner.key), it?.[inner.key], label, time, tk ? join(join(p, i), tk) : null));
        });
      }
    }
  }
  return out;
}

// The coordinates a pose's sliders offer: its own keys and fixed fields, and (for an open dict)
// every coordinate of the motion that is not a quaternion component.
export function poseCoordinates(pose, motion) {
  const names = [...pose.fixed, ...pose.keys.filter((k) => !pose.fixed.includes(k))];
  if (pose.open) for (const n of Object.keys(motion?.coordinates ?? {})) if (!names.includes(n) && !QUATERNION.test(n)) names.push(n);
  return names;
}

// A slider's range for one coordinate: the schema's bounds, else the joint's limits in the full
// model, else a turn either way for an angle, a metre either way of the current value for a length.
// (A constraint's coordinate map bounds every value by the same cap, a check of finiteness and
// no range of motion: its bounds are not used.)
export function sliderRange(pose, name, value, detail) {
  const node = childNode(pose.node, name);
  if (!pose.coords && node?.min !== undefined && node?.max !== undefined) return [node.min, node.max];
  const joint = detail?.bodies?.map((b) => b.joint).find((j) => (j?.name ?? '') === name);
  if (joint && joint.lower != null && joint.upper != null) return [joint.lower, joint.upper];
  if (joint?.type === 'prismatic' || /_(x|y|z)$/.test(name)) return [value - 1, value + 1];
  return [-Math.PI, Math.PI];
}

// The value a slider starts at: the spec's, else the motion's at the pose's time (its end for
// the event "end", else its start).
export function poseValue(spec, pose, name, motion) {
  const own = pose.path.split('.').reduce((v, k) => (v == null ? undefined : v[k]), spec)?.[name];
  if (typeof own === 'number') return own;
  const series = motion?.coordinates?.[name];
  if (series?.length) return sampleSeries(motion.times, series, poseTime(pose, motion) ?? motion.times[0]);
  return 0;
}

// A pose's time in the motion (s), or null when it has none the page can tell.
export const poseTime = (pose, motion) => (pose.time ?? (pose.event === 'end' ? motion?.times?.at(-1) ?? null : null));

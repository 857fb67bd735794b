// Where a spec keeps its phase durations (a jump's stance, flight, stance), found from the
// kind's form model rather than known by name, so the timeline can show and edit them for any
// kind that has them. Pure. What counts as phase durations (the shapes are tried in this order):
//   1. a list of numbers whose name says duration ("phase_durations": [0.3, 0.4, 0.3]); labels
//      from a sibling list of strings of the same length whose name says phase or schedule;
//   2. a list of objects whose name says phase, each with a number field "duration" (or
//      "duration_s", "time"); labels from the item's "name", "kind", "type", "mode" or "contact";
//   3. an object whose name says duration with number fields or values ("durations": {"stance":
//      0.3, "flight": 0.4}); labels are its keys;
//   4. an object whose name says phase whose fields are objects with a "duration".
// Searched at the top of the spec and one object below it. A null duration (free, for the solver
// to choose) is shown as free until a drag gives it a value.

import { childNode, isNumeric } from './schemaform.js';

const DURATION_KEYS = ['duration', 'duration_s', 'time'];
const LABEL_KEYS = ['name', 'kind', 'type', 'mode', 'contact'];
const saysDuration = (k) => /duration/i.test(k);
const saysPhase = (k) => /phase|schedule/i.test(k);
const join = (path, key) => (path === '' ? String(key) : `${path}.${key}`);

function entry(node, path, value, label) {
  const v = typeof value === 'number' && Number.isFinite(value) ? value : null;
  return { label, path, value: v, min: node.min ?? 0, minExclusive: node.min === undefined ? true : Boolean(node.minExclusive), max: node.max ?? Infinity };
}

function labelsBeside(obj, parentNode, n, skip) {
  for (const f of parentNode.fields) {
    if (f.key === skip || !saysPhase(f.key)) continue;
    const v = obj?.[f.key];
    if (Array.isArray(v) && v.length === n && v.every((x) => typeof x === 'string')) return v;
  }
  return null;
}

function groupAt(node, path, value, parentNode, parentValue) {
  const key = node.key;
  // 1. a list of numbers
  if (node.type === 'array' && saysDuration(key) && !node.prefix && isNumeric(node.items) && Array.isArray(value)) {
    const labels = labelsBeside(parentValue, parentNode, value.length, key);
    return value.map((v, i) => entry(node.items, join(path, i), v, labels?.[i] ?? `phase ${i + 1}`));
  }
  // 2. a list of objects with a duration
  if (node.type === 'array' && saysPhase(key) && node.items?.type === 'object' && Array.isArray(value)) {
    const dk = DURATION_KEYS.find((k) => node.items.fields.some((f) => f.key === k && isNumeric(f)));
    if (!dk) return null;
    const dnode = node.items.fields.find((f) => f.key === dk);
    return value.map((item, i) => {
      const lk = LABEL_KEYS.find((k) => typeof item?.[k] === 'string');
      return entry(dnode, join(join(path, i), dk), item?.[dk], lk ? item[lk] : `phase ${i + 1}`);
    });
  }
  if (node.type === 'object' && value && typeof value === 'object') {
    // 3. an object of numbers
    if (saysDuration(key)) {
      const keys = [...node.fields.filter(isNumeric).map((f) => f.key), ...(isNumeric(node.values) ? Object.keys(value).filter((k) => !node.fields.some((f) => f.key === k)) : [])];
      if (keys.length) return keys.map((k) => entry(childNode(node, k), join(path, k), value[k], k));
    }
    // 4. an object of phases with durations
    if (saysPhase(key)) {
      const out = [];
      for (const k of Object.keys(value)) {
        const child = childNode(node, k);
        const dk = child?.type === 'object' && DURATION_KEYS.find((d) => child.fields.some((f) => f.key === d && isNumeric(f)));
        if (dk) out.push(entry(child.fields.find((f) => f.key === dk), join(join(path, k), dk), value[k]?.[dk], k));
      }
      if (out.length) return out;
    }
  }
  return null;
}

// The phase durations of a spec: {path, entries: [{label, path, value, min, minExclusive, max}]},
// or null when the kind has none.
export function findPhases(model, spec) {
  if (!model || model.type !== 'object') return null;
  const levels = [{ node: model, path: '', value: spec }];
  for (const f of model.fields) if (f.type === 'object' && spec?.[f.key]) levels.push({ node: f, path: f.key, value: spec[f.key] });
  for (const { node, path, value } of levels) {
    for (const f of node.fields) {
      const entries = groupAt(f, join(path, f.key), value?.[f.key], node, value);
      if (entries && entries.length) return { path: join(path, f.key), entries };
    }
  }
  return null;
}

// Start and end time of each phase from its durations; free (null) ones share what is left of
// `total` equally (or get a tenth of it when nothing is left).
export function phaseSpans(entries, total = 0) {
  const fixed = entries.reduce((s, e) => s + (e.value ?? 0), 0);
  const free = entries.filter((e) => e.value === null).length;
  const share = free ? Math.max(total - fixed, 0.1 * total) / free : 0;
  let t = 0;
  return entries.map((e) => {
    const d = e.value ?? share;
    const span = { start: t, end: t + d, duration: d, free: e.value === null };
    t += d;
    return span;
  });
}

// A duration dragged to `value` (s), kept inside its bounds, to 10 ms: finer than a phase's
// time steps are (a 1 s jump in 40 steps has 25 ms ones), coarse enough to read.
export function clampDuration(e, value) {
  const step = 1e-2;
  const lo = e.minExclusive ? e.min + step : e.min;
  const v = Math.min(Math.max(Math.round(value / step) * step, lo), e.max);
  return Number(v.toFixed(2));
}

// The curve editor's logic: which series over time a spec holds that its schema declares editable
// (the server's `x-series` extension, models/fields.py time_series), their points, and the spec
// edit a point moved, added or deleted makes. Pure (no DOM), so node's test runner checks it.
//
// Layouts (as the server declares them):
//   samples   the field is {times, values: {name: [one per time]}} (a simulate's controls, an
//             inverse's trajectory): the names share the times
//   columns   the field is {name: [one per time]} on the times of the sibling field `times` (a
//             hybrid's motion and force): every such field on those times shares them
//   keyframes the field is {name: {keyframes: [{time, value: [...]}], ...}} (a tracking figure's
//             joints): each name has its own times; a value of n numbers is n series
// Where times are shared, moving a point's time moves that sample for every series on those
// times, and adding or deleting a point adds or deletes the sample in all of them (the others get
// their own value there, linearly interpolated, so their curves keep their shape).
// An edit is {values: {path: new value}, label, index}: the fields to set in one command
// (commands.js setSpecFields), and the index of the point afterwards; null when refused.

export const MIN_GAP = 1e-3;      // s between two points of one series (a step of the usual dt)
const TIME_DECIMALS = 4;          // 0.1 ms
const VALUE_DECIMALS = 4;
const MAX_DEPTH = 12;

const round = (v, d) => Number(v.toFixed(d));
const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
const isNumbers = (v) => Array.isArray(v) && v.every((x) => typeof x === 'number');
const join = (path, k) => (path === '' ? String(k) : `${path}.${k}`);
const parentOf = (path) => (path.includes('.') ? path.slice(0, path.lastIndexOf('.')) : '');
const lastKey = (path) => path.slice(path.lastIndexOf('.') + 1);

function get(obj, path) {
  let node = obj;
  for (const k of path === '' ? [] : path.split('.')) {
    if (node === null || typeof node !== 'object') return undefined;
    node = node[k];
  }
  return node;
}

function deref(root, s) {
  let out = s ?? {};
  for (let i = 0; i < 32 && (out.$ref || (Array.isArray(out.allOf) && out.allOf.length === 1)); i++) {
    if (out.$ref) {
      const { $ref, ...own } = out;
      let target = root;
      for (const part of $ref.replace(/^#\//, '').split('/')) target = target?.[part];
      out = { ...(target ?? {}), ...own };
    } else {
      const { allOf, ...own } = out;
      out = { ...allOf[0], ...own };
    }
  }
  return out;
}

const typeOf = (v) => (Array.isArray(v) ? 'array' : v === null ? 'null' : typeof v === 'object' ? 'object' : typeof v);

// The branch of a union a value is: the one its discriminator (or a constant field) names, else
// the first of the value's JSON type.
function branchOf(root, s, branches, value) {
  const all = branches.map((b) => deref(root, b));
  const tag = s.discriminator?.propertyName;
  if (tag && isObject(value)) {
    const hit = all.find((b) => deref(root, b.properties?.[tag]).const === value[tag]);
    if (hit) return hit;
  }
  const t = typeOf(value);
  const kinds = all.filter((b) => b.type === t || (t === 'number' && b.type === 'integer'));
  if (t === 'object') {
    const tagged = kinds.find((b) => Object.entries(b.properties ?? {}).some(([k, p]) => 'const' in deref(root, p) && deref(root, p).const === value[k]));
    if (tagged) return tagged;
  }
  return kinds[0] ?? null;
}

// Every series the spec holds in a field whose schema declares `x-series`, in the spec's order:
// [{key, label, layout, field, name, component, timesPath, min, motion: {group, name}}].
export function declaredSeries(schema, spec) {
  const out = [];
  if (!schema || !isObject(spec)) return out;
  const walk = (raw, value, path, holder, depth) => {
    if (depth > MAX_DEPTH || value === undefined || value === null) return;
    const s = deref(schema, raw);
    if (isObject(s['x-series'])) { collect(s['x-series'], value, path, holder, out); return; }
    const union = s.anyOf ?? s.oneOf;
    if (Array.isArray(union)) {
      const b = branchOf(schema, s, union, value);
      if (b) walk(b, value, path, holder, depth + 1);
      return;
    }
    if (Array.isArray(value)) {
      value.forEach((v, i) => { const item = s.prefixItems?.[i] ?? s.items; if (item) walk(item, v, join(path, i), value, depth + 1); });
    } else if (isObject(value)) {
      for (const [k, v] of Object.entries(value)) {
        if (k.includes('.')) continue; // not addressable by a dotted path
        const sub = s.properties?.[k] ?? (isObject(s.additionalProperties) ? s.additionalProperties : null);
        if (sub) walk(sub, v, join(path, k), value, depth + 1);
      }
    }
  };
  walk(schema, spec, '', null, 0);
  return out;
}

function collect(decl, value, field, holder, out) {
  const base = { layout: decl.layout, field, min: Math.max(1, decl.min_samples ?? 1) };
  const key = lastKey(field);
  const motion = (name) => ({ group: decl.motion ?? null, name });
  const add = (name, extra) => out.push({ ...base, key: `${field}|${name}|${extra.component ?? 0}`, name, component: 0, ...extra });
  if (decl.layout === 'samples') {
    if (!isNumbers(value?.times) || !isObject(value.values)) return;
    for (const [name, vals] of Object.entries(value.values)) {
      if (isNumbers(vals) && vals.length === value.times.length) add(name, { label: `${key}: ${name}`, timesPath: join(field, 'times'), motion: motion(name) });
    }
  } else if (decl.layout === 'columns') {
    const timesPath = join(parentOf(field), decl.times ?? 'times');
    const times = holder?.[decl.times ?? 'times'];
    if (!isNumbers(times) || !isObject(value)) return;
    for (const [name, vals] of Object.entries(value)) {
      if (isNumbers(vals) && vals.length === times.length) add(name, { label: `${key}: ${name}`, timesPath, motion: motion(name) });
    }
  } else if (decl.layout === 'keyframes') {
    if (!isObject(value)) return;
    const prefix = decl.qualified_by && typeof holder?.[decl.qualified_by] === 'string' ? `${holder[decl.qualified_by]}.` : '';
    for (const [name, path] of Object.entries(value)) {
      const kfs = path?.keyframes;
      if (!Array.isArray(kfs) || !kfs.length || !kfs.every((k) => typeof k?.time === 'number' && isNumbers(k.value))) continue;
      const size = kfs[0].value.length;
      for (let j = 0; j < size; j++) {
        const shown = size === 1 ? `${prefix}${name}` : `${prefix}${name}[${j}]`;
        add(name, { label: `${key}: ${shown}`, component: j, timesPath: null, motion: motion(size === 1 ? `${prefix}${name}` : null) });
      }
    }
  }
}

// [{time, value}] of one series in the spec, in time order.
export function seriesPoints(spec, series) {
  const f = get(spec, series.field);
  if (series.layout === 'keyframes') return (f?.[series.name]?.keyframes ?? []).map((k) => ({ time: k.time, value: k.value[series.component] }));
  const times = get(spec, series.timesPath) ?? [];
  const vals = series.layout === 'samples' ? f?.values?.[series.name] : f?.[series.name];
  return times.map((t, i) => ({ time: t, value: vals?.[i] }));
}

// [lo, hi] of the points' values / times, so the plot's axes hold every point.
export function pointsExtent(points, what = 'value') {
  if (!points.length) return null;
  let lo = Infinity;
  let hi = -Infinity;
  for (const p of points) { lo = Math.min(lo, p[what]); hi = Math.max(hi, p[what]); }
  return [lo, hi];
}

// Linear interpolation, held at the ends (as Samples are read on the server).
export function interpolate(times, values, t) {
  const n = times.length;
  if (!n) return 0;
  if (t <= times[0]) return values[0];
  if (t >= times[n - 1]) return values[n - 1];
  let i = 1;
  while (times[i] < t) i++;
  const a = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return values[i - 1] + a * (values[i] - values[i - 1]);
}

// The time range a point may be moved in: after its predecessor, before its successor (the first
// one not below 0, unless it already was).
export function timeBounds(points, index) {
  const lo = index > 0 ? points[index - 1].time + MIN_GAP : Math.min(0, points[0]?.time ?? 0);
  const hi = index < points.length - 1 ? points[index + 1].time - MIN_GAP : Infinity;
  return [lo, hi];
}
export const clampTime = (points, index, t) => { const [lo, hi] = timeBounds(points, index); return Math.min(Math.max(t, lo), hi); };

// The columns fields sharing one times field (those of `series` included) and their values.
function columnsOn(spec, all, timesPath) {
  const fields = [...new Set(all.filter((s) => s.layout === 'columns' && s.timesPath === timesPath).map((s) => s.field))];
  return fields.map((f) => [f, get(spec, f) ?? {}]);
}

const splice = (list, index, del, ...items) => { const out = [...list]; out.splice(index, del, ...items); return out; };
const named = (verb, series, index) => `${verb} ${series.label} point ${index + 1}`;

// The point `index` of `series` moved to (time, value) (time kept between its neighbours).
export function moveEdit(spec, series, index, { time, value }) {
  const points = seriesPoints(spec, series);
  if (!(index >= 0 && index < points.length)) return null;
  const t = round(clampTime(points, index, time), TIME_DECIMALS);
  const v = round(value, VALUE_DECIMALS);
  const f = get(spec, series.field);
  const label = named('move', series, index);
  if (series.layout === 'keyframes') {
    const path = f[series.name];
    const k = path.keyframes[index];
    const moved = { ...k, time: t, value: splice(k.value, series.component, 1, v) };
    return { values: { [series.field]: { ...f, [series.name]: { ...path, keyframes: splice(path.keyframes, index, 1, moved) } } }, label, index };
  }
  const times = splice(get(spec, series.timesPath), index, 1, t);
  if (series.layout === 'samples') {
    return { values: { [series.field]: { ...f, times, values: { ...f.values, [series.name]: splice(f.values[series.name], index, 1, v) } } }, label, index };
  }
  return { values: { [series.timesPath]: times, [series.field]: { ...f, [series.name]: splice(f[series.name], index, 1, v) } }, label, index };
}

// A point of `series` added at (time, value); refused within MIN_GAP of a point of its times.
// `all`: every declared series (declaredSeries), for the columns that share the times.
export function addEdit(spec, series, { time, value }, all = [series]) {
  const points = seriesPoints(spec, series);
  const t = round(Math.max(time, Math.min(0, points[0]?.time ?? 0)), TIME_DECIMALS);
  const v = round(value, VALUE_DECIMALS);
  if (points.some((p) => Math.abs(p.time - t) < MIN_GAP)) return null;
  const index = points.filter((p) => p.time < t).length;
  const label = `add ${series.label} point at ${t.toFixed(3)} s`;
  const f = get(spec, series.field);
  const others = (times, vals) => round(interpolate(times, vals, t), VALUE_DECIMALS);
  if (series.layout === 'keyframes') {
    const path = f[series.name];
    const kt = path.keyframes.map((k) => k.time);
    const vector = path.keyframes[0].value.map((_, j) => (j === series.component ? v : others(kt, path.keyframes.map((k) => k.value[j]))));
    const keyframes = splice(path.keyframes, index, 0, { time: t, value: vector });
    return { values: { [series.field]: { ...f, [series.name]: { ...path, keyframes } } }, label, index };
  }
  const times = get(spec, series.timesPath);
  const insert = (name, vals) => splice(vals, index, 0, name === series.name ? v : others(times, vals));
  const newTimes = splice(times, index, 0, t);
  if (series.layout === 'samples') {
    const values = Object.fromEntries(Object.entries(f.values).map(([n, vals]) => [n, insert(n, vals)]));
    return { values: { [series.field]: { ...f, times: newTimes, values } }, label, index };
  }
  const out = { [series.timesPath]: newTimes };
  for (const [field, cols] of columnsOn(spec, all, series.timesPath)) {
    out[field] = Object.fromEntries(Object.entries(cols).map(([n, vals]) => [n, field === series.field ? insert(n, vals) : splice(vals, index, 0, others(times, vals))]));
  }
  return { values: out, label, index };
}

// The point `index` of `series` deleted; refused when the series would have fewer points than the
// server takes (`min`, from the declaration).
export function deleteEdit(spec, series, index, all = [series]) {
  const points = seriesPoints(spec, series);
  if (!(index >= 0 && index < points.length) || points.length <= series.min) return null;
  const label = named('delete', series, index);
  const f = get(spec, series.field);
  const at = Math.min(index, points.length - 2);
  if (series.layout === 'keyframes') {
    const path = f[series.name];
    return { values: { [series.field]: { ...f, [series.name]: { ...path, keyframes: splice(path.keyframes, index, 1) } } }, label, index: at };
  }
  const times = splice(get(spec, series.timesPath), index, 1);
  if (series.layout === 'samples') {
    const values = Object.fromEntries(Object.entries(f.values).map(([n, vals]) => [n, splice(vals, index, 1)]));
    return { values: { [series.field]: { ...f, times, values } }, label, index: at };
  }
  const out = { [series.timesPath]: times };
  for (const [field, cols] of columnsOn(spec, all, series.timesPath)) {
    out[field] = Object.fromEntries(Object.entries(cols).map(([n, vals]) => [n, splice(vals, index, 1)]));
  }
  return { values: out, label, index: at };
}

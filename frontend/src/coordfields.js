// Coordinate maps of a spec (q0, v0, a pose constraint's q and v, a figure's q0): which rows the
// form shows for them, from the coordinates the server declares for the model the spec names
// (GET /api/models/{name}/coordinates: name, unit, range, neutral value). Pure, so node's test
// runner checks it.

// Ranges guessed for names the model does not declare: a turn either way, a figure's reach, a brisk speed.
const ANGLE = Math.PI;
const LENGTH = 2;
const SPEED = 10;

const round = (v) => Number(v.toFixed(6));

// One row per coordinate (rate false) or velocity (rate true) the server declares for the model
// (declared: GET /api/models/{name}/coordinates), in its order: {name, unit, min, max, neutral, step}.
export function coordinateRows(declared, { rate = false } = {}) {
  const entries = (rate ? declared?.velocities : declared?.coordinates) ?? [];
  return entries.map((c) => ({ name: c.name, unit: c.unit, min: round(c.lower), max: round(c.upper), neutral: c.neutral, step: round((c.upper - c.lower) / 200) }));
}

// Rows for names the spec sets that the model does not have (or for every name when the model is
// unknown): the unit and range guessed from the name, as a person would read it.
export function guessedRow(name, { rate = false } = {}) {
  const angle = /(^|_)(theta|angle|w[xyz])$/.test(name) || !/(^|_)([xyz]|v[xyz]|height|length)$/.test(name);
  const quat = !rate && /(^|_)q[wxyz]$/.test(name);
  const [min, max] = quat ? [-1, 1] : rate ? [-SPEED, SPEED] : angle ? [-ANGLE, ANGLE] : [-LENGTH, LENGTH];
  const unit = quat ? '' : angle ? (rate ? 'rad/s' : 'rad') : rate ? 'm/s' : 'm';
  return { name, unit, min: round(min), max: round(max), neutral: quat && name.endsWith('qw') ? 1 : 0, step: round((max - min) / 200), guessed: true };
}

// The rows a coordinate map shows: the model's, then any other name the value sets. A value given
// as a list (one per coordinate, as q0 may be) maps by position.
export function mapRows(declared, value, { rate = false } = {}) {
  const rows = declared ? coordinateRows(declared, { rate }) : [];
  const known = new Set(rows.map((r) => r.name));
  if (value && !Array.isArray(value) && typeof value === 'object') {
    for (const k of Object.keys(value)) if (!known.has(k)) rows.push(guessedRow(k, { rate }));
  }
  return rows.map((r, i) => ({ ...r, value: valueOf(value, r.name, i) }));
}

function valueOf(value, name, i) {
  if (Array.isArray(value)) return typeof value[i] === 'number' ? value[i] : undefined;
  return typeof value?.[name] === 'number' ? value[name] : undefined;
}

// The map after setting coordinate `name` (row `index`) to v, or removing it (v === null). A list
// stays a list (filled with the neutral values up to that place: a list cannot skip one); a map
// left empty becomes null where the field may be null (the neutral configuration, as unset).
export function setCoordinate(value, rows, index, v, { nullable = false } = {}) {
  if (Array.isArray(value)) {
    const out = rows.map((r, i) => (typeof value[i] === 'number' ? value[i] : r.neutral)).slice(0, Math.max(value.length, index + 1));
    out[index] = v === null ? rows[index].neutral : v;
    return out;
  }
  const out = { ...(value ?? {}) };
  if (v === null) delete out[rows[index].name];
  else out[rows[index].name] = v;
  return Object.keys(out).length === 0 && nullable ? null : out;
}

// The model a field at `path` belongs to: the nearest enclosing object (a tracking figure) or the
// spec naming a model by name; else, for a control graph naming a preset, the preset's model
// (presets: [{name, model}] from GET /api/graphs). null for an inline model or none.
export function modelNameFor(spec, path, presets = []) {
  const parts = String(path).split('.');
  for (let n = parts.length - 1; n >= 0; n--) {
    const holder = parts.slice(0, n).reduce((v, k) => (v == null ? undefined : v[k]), spec);
    if (holder && typeof holder === 'object' && !Array.isArray(holder) && 'model' in holder) {
      return typeof holder.model === 'string' ? holder.model : null;
    }
  }
  return presetModel(spec, presets);
}

// The model a control graph's preset runs, when the spec names a preset and no model of its own.
export function presetModel(spec, presets = []) {
  if (typeof spec?.graph !== 'string') return null;
  return presets.find((p) => p.name === spec.graph)?.model ?? null;
}

// Coordinate maps of a spec (q0, v0, a pose constraint's q and v, a figure's q0): which rows the
// form shows for them, from the model the spec names (GET /api/models/{name}). Pure, so node's
// test runner checks it. Names follow the server's Model.coordinate_names() / velocity_names().

const Q_SUFFIXES = { planar: ['x', 'y', 'theta'], ball: ['qw', 'qx', 'qy', 'qz'], free: ['x', 'y', 'z', 'qw', 'qx', 'qy', 'qz'] };
const V_SUFFIXES = { planar: ['x', 'y', 'theta'], ball: ['wx', 'wy', 'wz'], free: ['vx', 'vy', 'vz', 'wx', 'wy', 'wz'] };
// Ranges where a joint states no limits: a turn either way, a figure's reach, a brisk speed.
const ANGLE = Math.PI;
const LENGTH = 2;
const SPEED = 10;

// What one degree of freedom is: an angle, a length or a quaternion component.
function dofKind(type, suffix) {
  if (type === 'revolute') return 'angle';
  if (type === 'prismatic') return 'length';
  if (/^q[wxyz]$/.test(suffix)) return 'quat';
  if (suffix === 'theta' || /^w[xyz]$/.test(suffix)) return 'angle';
  return 'length';
}

const round = (v) => Number(v.toFixed(6));

// One row per coordinate (rate false) or velocity (rate true) of a full model, in the server's
// order: {name, unit, min, max, neutral, step}. A 1-DOF joint's limits bound its slider.
export function coordinateRows(model, { rate = false } = {}) {
  const rows = [];
  for (const b of model?.bodies ?? []) {
    const j = b.joint ?? {};
    const joint = j.name ?? b.name;
    const suffixes = (rate ? V_SUFFIXES : Q_SUFFIXES)[j.type];
    const dofs = suffixes ? suffixes.map((s) => [`${joint}_${s}`, s]) : j.type === 'revolute' || j.type === 'prismatic' ? [[joint, '']] : [];
    for (const [name, suffix] of dofs) {
      const kind = dofKind(j.type, suffix);
      const limited = !suffixes && !rate && typeof j.lower === 'number' && typeof j.upper === 'number' && j.upper > j.lower;
      let [min, max] = kind === 'quat' ? [-1, 1] : rate ? [-SPEED, SPEED] : kind === 'angle' ? [-ANGLE, ANGLE] : [-LENGTH, LENGTH];
      if (limited) [min, max] = [j.lower, j.upper];
      const unit = kind === 'quat' ? '' : kind === 'angle' ? (rate ? 'rad/s' : 'rad') : rate ? 'm/s' : 'm';
      rows.push({ name, unit, min: round(min), max: round(max), neutral: suffix === 'qw' && !rate ? 1 : 0, step: round((max - min) / 200) });
    }
  }
  return rows;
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
export function mapRows(model, value, { rate = false } = {}) {
  const rows = model ? coordinateRows(model, { rate }) : [];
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

// A task kind's JSON schema (as pydantic writes it) -> a form model: a tree of field nodes the
// spec form renders, with the bounds, units and defaults the schema states. Pure (no DOM), so
// node's test runner checks it. What the form cannot express (a union of several object types,
// a free-form value) becomes a 'json' node: a text field holding that part of the spec as JSON.
//
// Node: {key, label, description, unit, type, nullable, required, hasDefault, default, ...}
//   number | integer: min, max, minExclusive, maxExclusive
//   numtext: a number or a name/expression (one text field; the number's bounds as for number)
//   enum: options          const: value          object: fields [node], values (node | null)
//   array: items (node), prefix ([node] for a tuple), minItems, maxItems
// Paths are dotted ("target.x", "phases.1.duration"), as the server's 422s and the Motion's
// handles name fields; an array item's path is its parent's plus its index.

const MAX_DEPTH = 12; // a recursive $ref (a tree of specs) stops here as a 'json' node

function resolveRef(root, ref) {
  if (!ref.startsWith('#/')) throw new Error(`cannot resolve the schema reference ${ref}`);
  let node = root;
  for (const part of ref.slice(2).split('/')) {
    node = node?.[part.replace(/~1/g, '/').replace(/~0/g, '~')];
    if (node === undefined) throw new Error(`the schema reference ${ref} points nowhere`);
  }
  return node;
}

// Follows $ref (and pydantic's older allOf: [{$ref}]) and merges the referring schema's own
// keys (description, default, title) over the definition.
function deref(root, s) {
  let out = s ?? {};
  for (let i = 0; i < 32; i++) {
    if (out.$ref) {
      const { $ref, ...own } = out;
      out = { ...resolveRef(root, $ref), ...own };
    } else if (Array.isArray(out.allOf) && out.allOf.length === 1) {
      const { allOf, ...own } = out;
      out = { ...deref(root, allOf[0]), ...own };
    } else {
      return out;
    }
  }
  throw new Error('the schema references itself in a loop');
}

const isNull = (s) => s?.type === 'null';

// "particle mass (kg)" -> "kg": units are written last, in parentheses, by convention.
export function unitOf(description) {
  const m = /\(([^()]{1,24})\)\s*\.?\s*$/.exec(description ?? '');
  return m ? m[1] : '';
}

export function humanize(key) {
  return String(key).replace(/_/g, ' ');
}

function bounds(s) {
  const out = {};
  if (typeof s.minimum === 'number') out.min = s.minimum;
  if (typeof s.exclusiveMinimum === 'number') { out.min = s.exclusiveMinimum; out.minExclusive = true; }
  if (typeof s.maximum === 'number') out.max = s.maximum;
  if (typeof s.exclusiveMaximum === 'number') { out.max = s.exclusiveMaximum; out.maxExclusive = true; }
  return out;
}

function build(root, raw, key, depth) {
  let s = deref(root, raw);
  const node = {
    key, label: humanize(key), description: s.description ?? '', nullable: false,
    hasDefault: 'default' in s, default: s.default,
  };
  // T | None is the same field, switched off; a union of several non-null types is JSON text.
  const union = s.anyOf ?? s.oneOf;
  if (Array.isArray(union)) {
    const branches = union.map((b) => deref(root, b));
    const some = branches.filter((b) => !isNull(b));
    node.nullable = some.length < branches.length;
    const coords = coordinateMap(root, s['x-coordinates'], some);
    if (coords) return { ...node, ...coords, unit: '' };
    // A number or a name (a constraint's `at`: seconds or an event) or an expression (a law's gain): one text
    // field, read as a number when it reads as one.
    const number = some.find((b) => b.type === 'number' || b.type === 'integer');
    if (some.length === 2 && number && some.some((b) => b.type === 'string')) {
      return { ...node, type: 'numtext', ...bounds(number), unit: unitOf(node.description) };
    }
    const variants = some.length > 1 && depth <= MAX_DEPTH ? variantsOf(root, s, some, depth) : null;
    if (variants) return { ...node, type: 'variant', ...variants };
    // A model by name or inline: a picker of names, with the inline model as JSON text.
    if (key === 'model' && some.some((b) => b.type === 'string')) return { ...node, type: 'modelref', first: { key, type: 'string', hasDefault: false } };
    // Several shapes: JSON text, starting (when a default is needed) from the first shape's.
    if (some.length !== 1) return { ...node, type: 'json', first: some.length && depth <= MAX_DEPTH ? build(root, some[0], key, depth + 1) : null };
    const { anyOf, oneOf, discriminator, ...own } = s;
    s = { ...some[0], ...own };
    if (!node.description) node.description = s.description ?? '';
  }
  if (Array.isArray(s.type)) { // ["number", "null"]
    node.nullable = node.nullable || s.type.includes('null');
    const types = s.type.filter((t) => t !== 'null');
    if (types.length !== 1) return { ...node, type: 'json' };
    s = { ...s, type: types[0] };
  }
  node.unit = unitOf(node.description);
  if (depth > MAX_DEPTH) return { ...node, type: 'json' };

  if ('const' in s) return { ...node, type: 'const', value: s.const };
  if (Array.isArray(s.enum)) return { ...node, type: 'enum', options: s.enum };
  switch (s.type) {
    case 'number':
    case 'integer': // `x-scene: {widget: "slider", min, max}`: a slider over the 3D view too (sceneslider.js)
      return { ...node, type: s.type, ...bounds(s), ...(s['x-scene'] ? { scene: s['x-scene'] } : {}) };
    case 'boolean':
    case 'string':
      return { ...node, type: s.type };
    case 'object': {
      const required = new Set(s.required ?? []);
      const fields = Object.entries(s.properties ?? {}).map(([k, v]) => ({ ...build(root, v, k, depth + 1), required: required.has(k) }));
      const extra = s.additionalProperties;
      const coords = fields.length === 0 && coordinateMap(root, s['x-coordinates'], [s]);
      if (coords) return { ...node, ...coords, unit: '' };
      const values = extra && typeof extra === 'object' ? build(root, extra, '*', depth + 1) : null;
      if (fields.length === 0 && !values) return { ...node, type: 'json' };
      return { ...node, type: 'object', fields, values };
    }
    case 'array': {
      const common = { minItems: s.minItems ?? 0, maxItems: s.maxItems ?? Infinity };
      if (Array.isArray(s.prefixItems)) {
        // A place the server names (its title: a point's x, y, z, a quaternion's w, x, y, z) is labelled so.
        const place = (p, i) => { const n = build(root, p, String(i), depth + 1); const t = deref(root, p).title; return t ? { ...n, label: t } : n; };
        return { ...node, type: 'array', ...common, prefix: s.prefixItems.map(place) };
      }
      if (!s.items) return { ...node, type: 'json' };
      return { ...node, type: 'array', ...common, items: build(root, s.items, '#', depth + 1) };
    }
    default:
      return { ...node, type: 'json' };
  }
}

// A map of numbers by coordinate name (q0, v0, a pose's q and v), perhaps also accepted as a
// list of numbers: the form shows one row per coordinate of the spec's model. The server declares
// it (`x-coordinates`: "q" for coordinates, "v" for velocities; models/fields.py), so a world
// axis map ("position": {"x": 0.4}) is never taken for one by its name or description.
const isNumberSchema = (b) => b?.type === 'number' || b?.type === 'integer';
function coordinateMap(root, declared, branches) {
  if (declared !== 'q' && declared !== 'v') return null;
  const dict = branches.find((b) => b.type === 'object' && !b.properties && isNumberSchema(deref(root, b.additionalProperties)));
  const others = branches.filter((b) => b !== dict);
  if (!dict || !others.every((b) => b.type === 'array' && isNumberSchema(deref(root, b.items)))) return null;
  const values = deref(root, dict.additionalProperties);
  return {
    type: 'coords', rate: declared === 'v',
    acceptsList: others.length > 0, values: { key: '*', label: '*', description: '', nullable: false, hasDefault: false, type: values.type, ...bounds(values) },
  };
}

// A union of object shapes told apart by one constant field (pydantic's discriminated union: a
// constraint's `type`, a script command's `command`): a picker of the shapes, then its fields.
function variantsOf(root, s, branches, depth) {
  if (!branches.every((b) => b.type === 'object' && b.properties)) return null;
  const tag = s.discriminator?.propertyName ?? Object.keys(branches[0].properties).find((k) => branches.every((b) => 'const' in (deref(root, b.properties[k]) ?? {})));
  if (!tag) return null;
  const variants = branches.map((b) => ({ value: deref(root, b.properties[tag])?.const, node: build(root, b, '', depth + 1) }));
  if (variants.some((v) => v.value === undefined)) return null;
  return { tag, variants };
}

// The variant an object value of a 'variant' node is (by its tag), else the first.
export function variantOf(node, value) {
  return node.variants.find((v) => v.value === value?.[node.tag]) ?? node.variants[0];
}

// The form model of a whole spec schema (its root is an object node with key '').
export function formModel(schema) {
  const root = build(schema, schema, '', 0);
  if (root.type !== 'object') throw new Error('a spec schema must describe an object');
  return { ...root, required: true };
}

// The node an array item or a dict value uses at index/key `k` (a tuple has one per place).
export function childNode(node, k, value) {
  if (node.type === 'variant') {
    const v = value && typeof value === 'object' ? variantOf(node, value) : node.variants.find((x) => x.node.fields.some((f) => f.key === String(k))) ?? node.variants[0];
    return childNode(v.node, k);
  }
  if (node.type === 'coords') return { ...node.values, key: String(k), label: String(k) };
  if (node.type === 'object') return node.fields.find((f) => f.key === String(k)) ?? (node.values && { ...node.values, key: String(k), label: humanize(k) });
  if (node.type === 'array') return node.prefix ? node.prefix[Number(k)] : node.items && { ...node.items, key: String(k), label: `${node.label} ${Number(k) + 1}` };
  return undefined;
}

// The node at a dotted path, following array indices and dict keys (and, given the spec, the
// shape each union value has; without it the first shape with that field).
export function nodeAt(model, path, spec) {
  let node = model;
  let value = spec;
  for (const k of path === '' ? [] : String(path).split('.')) {
    node = node && childNode(node, k, value);
    value = value == null ? undefined : value[k];
    if (!node) return undefined;
  }
  return node;
}

// A value a new field can start from: the schema's default, else something inside the bounds.
export function defaultValue(node) {
  if (node.hasDefault) return structuredClone(node.default);
  if (node.nullable && !node.required) return null;
  switch (node.type) {
    case 'const': return node.value;
    case 'enum': return node.options[0];
    case 'boolean': return false;
    case 'string': return '';
    case 'number':
    case 'numtext':
    case 'integer': return numberInside(node);
    case 'object': {
      const out = {};
      for (const f of node.fields) out[f.key] = defaultValue(f);
      return out;
    }
    case 'array':
      if (node.prefix) return node.prefix.map(defaultValue);
      return Array.from({ length: node.minItems }, () => defaultValue(node.items));
    case 'coords': return node.nullable ? null : {};
    case 'variant': return defaultValue({ ...node.variants[0].node, required: true });
    case 'modelref':
    case 'json': return node.first ? defaultValue({ ...node.first, required: true }) : null;
    default: return null;
  }
}

function numberInside({ type, min, max, minExclusive, maxExclusive }) {
  const ok = (v) => (min === undefined || (minExclusive ? v > min : v >= min)) && (max === undefined || (maxExclusive ? v < max : v <= max));
  const candidates = [0, 1, min, max, min + 1, max - 1, (min + max) / 2].filter((v) => Number.isFinite(v));
  const found = candidates.map((v) => (type === 'integer' ? Math.round(v) : v)).find(ok);
  return found ?? 0;
}

// A complete spec of this kind from the schema's defaults (every field written out, so the
// form and the JSON both show what the server will use).
// A schema's first example (pydantic's json_schema_extra={"examples": [...]}) is taken as it is.
export function defaultSpec(schema) {
  if (Array.isArray(schema.examples) && schema.examples[0] && typeof schema.examples[0] === 'object') return structuredClone(schema.examples[0]);
  return defaultValue({ ...formModel(schema), hasDefault: false });
}

// Text typed into a field -> {value} or {error} in words. The server stays the judge of
// bounds (its 422 names them); here only what cannot be sent at all is refused.
export function parseField(node, text) {
  const t = String(text).trim();
  if (t === '' && node.nullable) return { value: null };
  switch (node.type) {
    case 'number':
    case 'integer': {
      if (t === '') return { error: 'enter a number' };
      const v = Number(t);
      if (!Number.isFinite(v)) return { error: `"${t}" is not a number` };
      if (node.type === 'integer' && !Number.isInteger(v)) return { error: 'must be a whole number' };
      return { value: v };
    }
    case 'string': return { value: String(text) };
    case 'numtext': { // a number when the text reads as one, else the text (a name, an expression)
      if (t === '') return { error: 'enter a number or a name' };
      const v = Number(t);
      return { value: Number.isFinite(v) ? v : t };
    }
    case 'array': { // a list of numbers typed as "1, 2.5, 3"
      if (t === '') return { value: [] };
      const parts = t.split(/[\s,;]+/).filter(Boolean);
      const values = parts.map(Number);
      const bad = parts.find((p, i) => !Number.isFinite(values[i]));
      if (bad !== undefined) return { error: `"${bad}" is not a number` };
      return { value: values };
    }
    case 'modelref': // an inline model is typed as JSON text (a name is picked from a list)
    case 'json': {
      try { return { value: JSON.parse(t) }; } catch (err) { return { error: `not valid JSON: ${err.message}` }; }
    }
    default: return { value: text };
  }
}

export const isNumeric = (node) => node?.type === 'number' || node?.type === 'integer';
// An array the form shows as one text field of numbers ("1, 2, 3").
export const isNumberList = (node) => node?.type === 'array' && !node.prefix && isNumeric(node.items);

// The server's 422 detail ({loc, field, msg}) placed on the form's fields: each message goes to
// the deepest field the form shows on its path (a union's branch name in `loc` is skipped
// over); what names no shown field is `unplaced`, for the top of the form.
export function placeErrors(detail, shownPaths) {
  const shown = new Set(shownPaths);
  const byPath = new Map();
  const unplaced = [];
  for (const d of detail ?? []) {
    const loc = (Array.isArray(d.loc) ? d.loc : String(d.field ?? '').split('.')).map(String).filter((p) => p !== '');
    let path = null;
    for (let n = loc.length; n > 0 && path === null; n--) {
      const p = loc.slice(0, n).join('.');
      if (shown.has(p)) path = p;
    }
    const msg = d.msg ?? String(d);
    if (path === null) unplaced.push(loc.length ? `${loc.join('.')}: ${msg}` : msg);
    else byPath.set(path, [...(byPath.get(path) ?? []), msg]);
  }
  return { byPath, unplaced };
}

// Whether a spec schema has a top-level field (e.g. "warm_start", "model").
export function hasField(schema, name) {
  return Boolean(schema?.properties && name in schema.properties);
}

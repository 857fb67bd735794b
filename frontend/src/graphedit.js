// Editing a control_graph spec's graph from its picture: which spec fields a state's laws and
// an arrow's condition are, the numbers parameters stand for, and the new spec an edit makes.
// A spec naming a preset ("graph": "raibert_hopper") is first expanded into the preset's data
// (GET /api/graphs/{name}), since a name has no fields to change. Pure, apart from loadPreset.

import { getPath, setPath } from './specpath.js';

// Law fields that name things (a joint, a contact point) rather than hold a number.
const NAMES = new Set(['type', 'joint', 'body', 'foot', 'frame', 'reference', 'compensate']);

// The numbers of a law, each a number or an expression (a parameter's name is the simplest),
// as [{key, value}] with dotted keys for nested ones (balance.cd).
export function lawFields(law, prefix = '') {
  const out = [];
  for (const [key, value] of Object.entries(law ?? {})) {
    if (NAMES.has(key)) continue;
    if (typeof value === 'number' || typeof value === 'string') out.push({ key: prefix + key, value });
    else if (value && typeof value === 'object' && !Array.isArray(value)) out.push(...lawFields(value, `${prefix}${key}.`));
  }
  return out;
}

// What a law is, in a few words: "pd leg", "attitude body via hip".
export function lawTitle(law) {
  const via = law.body && law.joint ? `${law.body} via ${law.joint}` : law.joint ?? law.body ?? '';
  return `${law.type} ${via}`.trim();
}

// A parameter's value as the job will use it: the spec's override, else the graph's own.
export function parameterValue(spec, graph, name) {
  const own = spec?.parameters?.[name];
  if (typeof own === 'number') return own;
  const v = graph?.parameters?.[name];
  return typeof v === 'number' ? v : undefined;
}

// The parameters an expression reads (names in it that are parameters of the graph).
export function parametersIn(value, graph) {
  if (typeof value !== 'string') return [];
  const known = graph?.parameters ?? {};
  return [...new Set(value.match(/[A-Za-z_][A-Za-z_0-9]*/g) ?? [])].filter((n) => Object.hasOwn(known, n));
}

// Text typed into a law's field: a number when it reads as one, else an expression (the
// server parses it and names the field if it is not one). Empty is no value.
export function parseValue(text) {
  const s = String(text ?? '').trim();
  if (s === '') return null;
  const n = Number(s);
  return Number.isFinite(n) ? n : s;
}

// The graph a spec runs: inline, or the preset it names (presets: name -> {model, graph}).
export function graphOf(spec, presets) {
  const g = spec?.graph;
  if (typeof g === 'string') return presets.get(g)?.graph ?? null;
  return g && typeof g === 'object' ? g : null;
}

// The spec with a preset's name replaced by its data, and the preset's model written out when
// the spec names none (the server picks a named preset's own model by default, but not an
// inline graph's); with it the initial state the preset is written for, where the spec gives none
// and runs the preset's own model (as the server does for a named preset).
export function expandGraph(spec, preset) {
  if (typeof spec.graph !== 'string') return spec;
  if (!preset || preset.name !== spec.graph) throw new Error(`the data of graph preset ${spec.graph} is not at hand`);
  const out = { ...spec, graph: structuredClone(preset.graph) };
  if (out.model === undefined || out.model === null) out.model = preset.model;
  if (out.model === preset.model) {
    for (const field of ['q0', 'v0']) {
      if ((out[field] === undefined || out[field] === null) && preset[field]) out[field] = structuredClone(preset[field]);
    }
  }
  return out;
}

// The state and transition an arrow of the Motion's graph stands for. A Motion lists its edges
// state by state, each state's transitions in order, so the arrow is the k-th from its source.
export function edgeAddress(edges, index) {
  const e = edges[index];
  if (!e) return null;
  const k = edges.slice(0, index).filter((x) => x.source === e.source).length;
  return { state: e.source, transition: k };
}

// The spec path of a state's field ('states.2.laws.0.kp') or transition's ('states.2.transitions.0.condition').
export function statePath(graph, stateName) {
  const i = (graph?.states ?? []).findIndex((s) => s.name === stateName);
  return i < 0 ? null : `states.${i}`;
}

// The new spec after setting `path` (inside the graph) to `value`; a preset is expanded first.
export function editGraph(spec, preset, path, value) {
  const expanded = expandGraph(spec, preset);
  return setPath(expanded, `graph.${path}`, value);
}

// The new spec with a parameter overridden (the spec's `parameters`, no expansion needed).
export function editParameter(spec, name, value) {
  return { ...spec, parameters: { ...(spec.parameters ?? {}), [name]: value } };
}

// A server's 422 entry about the graph, in words a person reads beside the picture:
// "condition of compression → thrust: unexpected token ')' at column 20".
export function describeGraphError(d, graph) {
  const loc = (d.loc ?? String(d.field ?? '').split('.')).map(String);
  const at = loc.indexOf('graph');
  if (at < 0) return loc[0] === 'parameters' ? `parameters${loc.length > 1 ? ` ${loc.slice(1).join('.')}` : ''}: ${d.msg}` : null;
  const rest = loc.slice(at + 1);
  const state = rest[0] === 'states' ? getPath(graph, `states.${rest[1]}`) : null;
  if (state && rest[2] === 'transitions') {
    const t = state.transitions?.[Number(rest[3])];
    const what = rest[4] ?? 'transition';
    return `${what} of ${state.name} → ${t?.to ?? `transition ${rest[3]}`}: ${d.msg}`;
  }
  if (state && rest[2] === 'laws') {
    const law = state.laws?.[Number(rest[3])];
    return `${state.name}, ${law ? lawTitle(law) : `law ${rest[3]}`}${rest.length > 4 ? ` ${rest.slice(4).join('.')}` : ''}: ${d.msg}`;
  }
  return `graph${rest.length ? `.${rest.join('.')}` : ''}: ${d.msg}`;
}

// GET /api/graphs/{name}, once per name (`cache`: name -> preset).
export async function loadPreset(name, cache, fetchFn = fetch) {
  if (cache.has(name)) return cache.get(name);
  const res = await fetchFn(`/api/graphs/${encodeURIComponent(name)}`);
  let body = null;
  try { body = await res.json(); } catch { body = null; }
  if (!res.ok) throw new Error(body?.detail ?? `GET /api/graphs/${name} failed (HTTP ${res.status})`);
  cache.set(name, body);
  return body;
}

// --- the graph's structure: states, transitions and laws added, removed, renamed -------------
// Each edit returns {spec, label} (the new spec, the command's name), or throws a Refusal that
// says in words why the result would not be a graph the server runs (it checks the rest, with
// a 422 naming the field).

export class Refusal extends Error {}

export const STATE_NAME = /^[A-Za-z_][A-Za-z_0-9]*$/;
const MAX = { states: 64, laws: 64, transitions: 32 }; // as the server's schema bounds them

// The spec with its graph as data (a preset expanded) and a copy of that graph to change.
function editable(spec, preset) {
  let expanded;
  try { expanded = expandGraph(spec, preset); } catch (err) { throw new Refusal(err.message); }
  const graph = structuredClone(expanded.graph);
  if (!graph || typeof graph !== 'object' || !Array.isArray(graph.states)) throw new Refusal('the spec has no graph to edit');
  return { spec: { ...expanded, graph }, graph };
}

function stateOf(graph, name) {
  const state = graph.states.find((s) => s.name === name);
  if (!state) throw new Refusal(`the graph has no state ${name}`);
  state.laws ??= [];
  state.transitions ??= [];
  return state;
}

// The state at t = 0: the spec's initial_state, else the graph's initial, else its first.
export function initialState(spec, graph) {
  return spec?.initial_state ?? graph?.initial ?? graph?.states?.[0]?.name ?? null;
}

// A state name the graph does not have yet: base, base_2, base_3, ...
export function freshName(graph, base = 'state') {
  const taken = new Set((graph?.states ?? []).map((s) => s.name));
  if (!taken.has(base)) return base;
  for (let k = 2; ; k += 1) if (!taken.has(`${base}_${k}`)) return `${base}_${k}`;
}

function checkName(graph, name, except = null) {
  if (!name) throw new Refusal('a state needs a name');
  if (name.length > 64 || !STATE_NAME.test(name)) {
    throw new Refusal(`"${name}" is not a state name: a letter or _ first, then letters, digits or _ (at most 64)`);
  }
  if (name !== except && graph.states.some((s) => s.name === name)) throw new Refusal(`there is a state ${name} already`);
}

// A new state, with no laws (every joint limp) and no transitions out, at the end of the list.
export function addState(spec, preset, name = '') {
  const { spec: out, graph } = editable(spec, preset);
  const wanted = String(name ?? '').trim() || freshName(graph);
  checkName(graph, wanted);
  if (graph.states.length >= MAX.states) throw new Refusal(`a graph has at most ${MAX.states} states`);
  graph.states.push({ name: wanted, laws: [], transitions: [] });
  return { spec: out, label: `add state ${wanted}`, name: wanted };
}

// The state and every transition into it; refused for the state the run starts in (and the only one).
export function removeState(spec, preset, name) {
  const { spec: out, graph } = editable(spec, preset);
  stateOf(graph, name);
  if (graph.states.length === 1) throw new Refusal(`${name} is the graph's only state: a graph has at least one`);
  if (initialState(out, graph) === name) {
    throw new Refusal(`${name} is the initial state (the run starts in it): make another state initial first`);
  }
  graph.states = graph.states.filter((s) => s.name !== name);
  let cut = 0;
  for (const s of graph.states) {
    const kept = (s.transitions ?? []).filter((t) => t.to !== name);
    cut += (s.transitions ?? []).length - kept.length;
    s.transitions = kept;
  }
  const also = cut ? ` and ${cut} transition${cut === 1 ? '' : 's'} into it` : '';
  return { spec: out, label: `remove state ${name}${also}`, removedTransitions: cut };
}

// The state renamed, and every transition to it, the graph's initial and the spec's initial_state with it.
export function renameState(spec, preset, from, to) {
  const { spec: out, graph } = editable(spec, preset);
  const state = stateOf(graph, from);
  const name = String(to ?? '').trim();
  if (name === from) throw new Refusal(`the state is called ${from} already`);
  checkName(graph, name, from);
  state.name = name;
  for (const s of graph.states) for (const t of s.transitions ?? []) if (t.to === from) t.to = name;
  if (graph.initial === from) graph.initial = name;
  if (out.initial_state === from) out.initial_state = name;
  return { spec: out, label: `rename state ${from} to ${name}`, name };
}

// The state the run starts in: the spec's initial_state when it gives one, else the graph's.
export function makeInitial(spec, preset, name) {
  const { spec: out, graph } = editable(spec, preset);
  stateOf(graph, name);
  if (initialState(out, graph) === name) throw new Refusal(`${name} is the initial state already`);
  if (out.initial_state != null) out.initial_state = name; else graph.initial = name;
  return { spec: out, label: `start in ${name}` };
}

// A transition from `from` to `to` when `condition` holds (the house's expression language,
// checked by the server): tried after the state's others, or before them with first.
export function addTransition(spec, preset, from, to, condition, { first = false } = {}) {
  const { spec: out, graph } = editable(spec, preset);
  const state = stateOf(graph, from);
  if (!to || !graph.states.some((s) => s.name === to)) {
    throw new Refusal(`a transition to nothing: ${to ? `${to} is not a state` : 'pick the state it goes to'}; states: ${graph.states.map((s) => s.name).join(', ')}`);
  }
  const cond = String(condition ?? '').trim();
  if (!cond) throw new Refusal(`a transition ${from} → ${to} needs a condition, e.g. time >= 0.2 or contact(foot)`);
  if (cond.length > 500) throw new Refusal('a condition has at most 500 characters');
  if (state.transitions.length >= MAX.transitions) throw new Refusal(`a state has at most ${MAX.transitions} transitions`);
  const t = { to, condition: cond };
  if (first) state.transitions.unshift(t); else state.transitions.push(t);
  return { spec: out, label: `add transition ${from} → ${to}`, index: first ? 0 : state.transitions.length - 1 };
}

// The k-th transition out of a state.
export function removeTransition(spec, preset, from, k) {
  const { spec: out, graph } = editable(spec, preset);
  const state = stateOf(graph, from);
  const t = state.transitions[k];
  if (!t) throw new Refusal(`${from} has no transition ${k + 1}`);
  state.transitions.splice(k, 1);
  return { spec: out, label: `remove transition ${from} → ${t.to}` };
}

export function addLaw(spec, preset, stateName, law) {
  const { spec: out, graph } = editable(spec, preset);
  const state = stateOf(graph, stateName);
  if (!law?.type) throw new Refusal('pick the type of law to add');
  if (state.laws.length >= MAX.laws) throw new Refusal(`a state has at most ${MAX.laws} laws`);
  state.laws.push(structuredClone(law));
  return { spec: out, label: `add ${lawTitle(law)} in ${stateName}`, index: state.laws.length - 1 };
}

export function removeLaw(spec, preset, stateName, j) {
  const { spec: out, graph } = editable(spec, preset);
  const state = stateOf(graph, stateName);
  const law = state.laws[j];
  if (!law) throw new Refusal(`${stateName} has no law ${j + 1}`);
  state.laws.splice(j, 1);
  return { spec: out, label: `remove ${lawTitle(law)} from ${stateName}` };
}

// --- new laws from the server's schema --------------------------------------------------------
// The law types a state may hold are the schema's (State.laws, a union keyed by `type`); a new
// law gets every number its schema gives a default for (so its editor shows them), 0 for a
// required number without one, and for its required names (joint, body, foot) the model's.

// Which of the model's names a law's name field takes. The schema says only "a string" here;
// the server checks it against the model (schema.py's Joint, BallJoint, BodyName, Point).
const BALL_LAWS = new Set(['ball_pd', 'attitude_3d', 'foot_placement_3d']);
export function nameKind(type, key) {
  if (key === 'joint') return BALL_LAWS.has(type) ? 'ball' : 'joint';
  if (key === 'body' || key === 'reference') return 'body';
  if (key === 'foot') return 'point';
  return null;
}

// What a model's names are, as the server's model_names (schema.py) reads them: actuated 1-DOF
// joints, actuated ball joints (all three axes), contact points, bodies and each joint's parent body.
export function modelNames(model) {
  const bodies = model?.bodies ?? [];
  const actuators = model?.actuators ?? [];
  const actuated = new Set(actuators.map((a) => a.joint));
  const axes = new Set(actuators.map((a) => `${a.joint}:${a.dof ?? 0}`));
  const jointName = (b) => b.joint?.name ?? b.name;
  const oneDof = (b) => ['revolute', 'prismatic'].includes(b.joint?.type);
  return {
    joint: bodies.filter((b) => oneDof(b) && actuated.has(jointName(b))).map(jointName),
    ball: bodies.filter((b) => b.joint?.type === 'ball' && [0, 1, 2].every((k) => axes.has(`${jointName(b)}:${k}`))).map(jointName),
    point: bodies.flatMap((b) => (b.contacts ?? []).map((c) => c.name)),
    body: bodies.map((b) => b.name),
    parent: Object.fromEntries(bodies.filter((b) => b.parent != null).map((b) => [jointName(b), b.parent])),
  };
}

// Without the model at hand: the names the graph's own laws and conditions use.
export function namesInGraph(graph) {
  const out = { joint: new Set(), ball: new Set(), point: new Set(), body: new Set(), parent: {} };
  for (const s of graph?.states ?? []) {
    for (const law of s.laws ?? []) {
      for (const key of ['joint', 'body', 'foot']) {
        const kind = nameKind(law.type, key);
        if (typeof law[key] === 'string' && kind) out[kind].add(law[key]);
      }
      if (law.balance?.reference) out.body.add(law.balance.reference);
      if (law.body && law.joint) out.parent[law.joint] = law.body;
    }
    for (const t of s.transitions ?? []) {
      for (const m of String(t.condition ?? '').matchAll(/\b(contact|force|px|pvx|height|pz|pvz)\(\s*([A-Za-z_][A-Za-z_0-9.]*)\s*\)/g)) out.point.add(m[2]);
    }
  }
  return { joint: [...out.joint], ball: [...out.ball], point: [...out.point], body: [...out.body], parent: out.parent };
}

const refName = (ref) => String(ref ?? '').split('/').pop();
const isNumberish = (p) => p?.type === 'number' || p?.type === 'integer'
  || (Array.isArray(p?.anyOf) && p.anyOf.some((a) => a.type === 'number'));

// The law types of the spec schema (a control_graph task's spec_schema), in its order, each
// {type, title, description, law, missing}: the new law it makes for a state holding `laws`,
// or `missing`, the words saying which name the model lacks for it (a planar model has no ball joints).
export function lawChoices(schema, names, laws = []) {
  const defs = schema?.$defs ?? {};
  const items = defs.State?.properties?.laws?.items;
  const order = (items?.oneOf ?? []).map((o) => refName(o.$ref));
  const rank = (ref) => { const i = order.indexOf(refName(ref)); return i < 0 ? order.length : i; };
  const mapping = Object.entries(items?.discriminator?.mapping ?? {}).sort(([, a], [, b]) => rank(a) - rank(b));
  const driven = new Set(laws.map((l) => l.joint));
  return mapping.map(([type, ref]) => {
    const def = defs[refName(ref)] ?? {};
    const required = new Set(def.required ?? []);
    const law = { type };
    let missing = null;
    const props = Object.entries(def.properties ?? {});
    props.sort(([a], [b]) => (b === 'joint') - (a === 'joint')); // the joint first: an attitude's body is its parent
    for (const [key, prop] of props) {
      if (key === 'type') continue;
      const kind = nameKind(type, key);
      if (kind) {
        if (!required.has(key)) continue;
        let pool = names?.[kind] ?? [];
        if (key === 'body' && law.joint && names?.parent?.[law.joint]) pool = [names.parent[law.joint], ...pool];
        if (key === 'joint' && 'body' in (def.properties ?? {})) pool = pool.filter((j) => names?.parent?.[j]);
        const pick = pool.find((n) => key !== 'joint' || !driven.has(n)) ?? pool[0];
        if (pick === undefined) { missing ??= `the model has no ${{ joint: 'actuated joint', ball: 'actuated ball joint', point: 'contact point', body: 'body' }[kind]} for its ${key}`; continue; }
        law[key] = pick;
      } else if (isNumberish(prop)) {
        if (typeof prop.default === 'number') law[key] = prop.default;
        else if (required.has(key)) law[key] = 0;
      }
    }
    // joint before body in the law's text, as the presets write them
    const ordered = law.body !== undefined ? { type, body: law.body, ...law } : law;
    return { type, title: def.title ?? type, description: def.description ?? '', law: ordered, missing };
  });
}

// The names a law's name field may take: the model's of its kind (the current one first if it is not among them).
export function nameChoices(names, type, key, current) {
  const kind = nameKind(type, key);
  const pool = kind ? [...(names?.[kind] ?? [])] : [];
  if (current !== undefined && !pool.includes(current)) pool.unshift(current);
  return pool;
}

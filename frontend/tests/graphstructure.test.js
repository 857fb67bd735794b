// The control graph's structure edits (graphedit.js): the new spec each makes (a preset expanded
// first), a rename followed by every transition naming the state, the edits refused in words,
// the law types and defaults read from the server's schema, and the layout staying legible as
// states and arrows come and go.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { boxesOverlap, labelBox, layoutGraph } from '../src/graphlayout.js';
import {
  addLaw, addState, addTransition, freshName, initialState, lawChoices, makeInitial, modelNames, nameChoices,
  namesInGraph, Refusal, removeLaw, removeState, removeTransition, renameState,
} from '../src/graphedit.js';

const HOPPER = {
  parameters: { thrust: 40 },
  memory: { stance_start: 0 },
  initial: 'flight',
  states: [
    { name: 'flight', laws: [{ type: 'pd', joint: 'leg', target: 0, kp: 1000, kd: 20 }],
      transitions: [{ to: 'touchdown', condition: 'contact(foot)', set: { stance_start: 't' } }] },
    { name: 'touchdown', laws: [], transitions: [{ to: 'compression', condition: 'time >= 0.01' }] },
    { name: 'compression', laws: [{ type: 'attitude', body: 'body', joint: 'hip', target: 0, kp: 300, kd: 40 }],
      transitions: [{ to: 'thrust', condition: 'rate(leg) >= 0' }, { to: 'flight', condition: 'not contact(foot)' }] },
    { name: 'thrust', laws: [{ type: 'attitude', body: 'body', joint: 'hip', target: 0, kp: 300, kd: 40 }, { type: 'thrust', joint: 'leg', force: 'thrust' }],
      transitions: [{ to: 'flight', condition: 'not contact(foot)' }] },
  ],
};
const PRESET = { name: 'raibert_hopper', model: 'raibert_hopper', graph: HOPPER, q0: { base_y: 0.8 } };
const NAMED = { kind: 'control_graph', graph: 'raibert_hopper', duration: 1 };
const INLINE = { kind: 'control_graph', model: 'raibert_hopper', graph: HOPPER, duration: 1 };
const FROZEN = JSON.stringify(HOPPER);
const names = (spec) => spec.graph.states.map((s) => s.name);
const refused = (fn, words) => assert.throws(fn, (err) => err instanceof Refusal && words.test(err.message), `refused with ${words}`);

// The hopper model's shape as GET /api/models/raibert_hopper serves it (trimmed to what names need).
const HOPPER_MODEL = {
  name: 'raibert_hopper', planar: true,
  bodies: [
    { name: 'body', joint: { name: 'base', type: 'planar' } },
    { name: 'leg_upper', parent: 'body', joint: { name: 'hip', type: 'revolute' } },
    { name: 'leg_lower', parent: 'leg_upper', joint: { name: 'leg', type: 'prismatic' }, contacts: [{ name: 'foot' }] },
  ],
  actuators: [{ name: 'hip_motor', joint: 'hip' }, { name: 'leg_thrust', joint: 'leg' }],
};
// The schema's shape (a control_graph spec_schema, trimmed): the law union and three of its members.
const VALUE = { anyOf: [{ type: 'number' }, { type: 'string' }] };
const SCHEMA = {
  $defs: {
    State: { properties: { laws: { items: { discriminator: { propertyName: 'type', mapping: { pd: '#/$defs/PD', thrust: '#/$defs/Thrust', attitude: '#/$defs/Attitude', ball_pd: '#/$defs/BallPD' } } } } } },
    PD: { title: 'PD', description: 'tau = kp (target - angle) - kd rate', required: ['type', 'joint'],
      properties: { type: { const: 'pd' }, joint: { type: 'string' }, target: { ...VALUE, default: 0 }, kp: { ...VALUE, default: 300 }, kd: { ...VALUE, default: 30 }, frame: { enum: ['joint', 'world'], default: 'joint' }, balance: { anyOf: [{ $ref: '#/$defs/Balance' }, { type: 'null' }], default: null } } },
    Thrust: { required: ['type', 'joint', 'force'], properties: { type: { const: 'thrust' }, joint: { type: 'string' }, force: VALUE } },
    Attitude: { required: ['type', 'body', 'joint'], properties: { type: { const: 'attitude' }, body: { type: 'string' }, joint: { type: 'string' }, compensate: { type: 'array', items: { type: 'string' } }, target: { ...VALUE, default: 0 }, kp: { ...VALUE, default: 300 }, kd: { ...VALUE, default: 30 } } },
    BallPD: { required: ['type', 'joint'], properties: { type: { const: 'ball_pd' }, joint: { type: 'string' }, kp: { ...VALUE, default: 300 } } },
  },
};

test('a state added to a preset-named spec: the preset expanded with its model and start, the state appended, nothing else changed', () => {
  const { spec, label, name } = addState(NAMED, PRESET, ' hold ');
  assert.equal(name, 'hold');
  assert.equal(label, 'add state hold');
  assert.equal(spec.model, 'raibert_hopper');
  assert.deepEqual(spec.q0, { base_y: 0.8 });
  assert.equal(spec.duration, 1);
  assert.deepEqual(names(spec), ['flight', 'touchdown', 'compression', 'thrust', 'hold']);
  assert.deepEqual(spec.graph.states[4], { name: 'hold', laws: [], transitions: [] });
  assert.deepEqual(spec.graph.states.slice(0, 4), HOPPER.states);
  assert.equal(JSON.stringify(HOPPER), FROZEN, 'the preset data is not changed');
  assert.equal(NAMED.graph, 'raibert_hopper', 'nor the spec');
  // No name typed: a fresh one; a taken or malformed one is refused.
  assert.equal(addState(INLINE, null, '').name, 'state');
  assert.equal(freshName({ states: [{ name: 'state' }, { name: 'state_2' }] }), 'state_3');
  refused(() => addState(INLINE, null, 'thrust'), /there is a state thrust already/);
  refused(() => addState(INLINE, null, '2fast'), /not a state name/);
  refused(() => addState(INLINE, null, 'a b'), /not a state name/);
  refused(() => addState({ ...NAMED }, null), /not at hand/);
});

test('a state removed takes the transitions into it along; the initial state and the only one are refused', () => {
  const { spec, label } = removeState(INLINE, null, 'thrust');
  assert.deepEqual(names(spec), ['flight', 'touchdown', 'compression']);
  assert.deepEqual(spec.graph.states[2].transitions, [{ to: 'flight', condition: 'not contact(foot)' }]);
  assert.equal(label, 'remove state thrust and 1 transition into it');
  assert.equal(removeState(removeState(INLINE, null, 'thrust').spec, null, 'compression').label, 'remove state compression and 1 transition into it');
  // The initial state, however it is named as such.
  refused(() => removeState(INLINE, null, 'flight'), /flight is the initial state/);
  refused(() => removeState({ ...INLINE, initial_state: 'touchdown' }, null, 'touchdown'), /touchdown is the initial state/);
  const noInitial = { ...INLINE, graph: { ...HOPPER, initial: undefined } };
  refused(() => removeState(noInitial, null, 'flight'), /initial state/); // the first, by default
  assert.equal(initialState(noInitial, noInitial.graph), 'flight');
  refused(() => removeState({ ...INLINE, graph: { states: [{ name: 'only' }] } }, null, 'only'), /only state/);
  refused(() => removeState(INLINE, null, 'ghost'), /no state ghost/);
  // Another state made initial first, then the old one goes.
  const moved = makeInitial(INLINE, null, 'touchdown');
  assert.equal(moved.spec.graph.initial, 'touchdown');
  assert.equal(makeInitial({ ...INLINE, initial_state: 'flight' }, null, 'thrust').spec.initial_state, 'thrust');
  assert.deepEqual(names(removeState(moved.spec, null, 'flight').spec), ['touchdown', 'compression', 'thrust']);
  refused(() => makeInitial(INLINE, null, 'flight'), /initial state already/);
});

test('a rename is followed by every transition to the state, the graph\'s initial and the spec\'s initial_state', () => {
  const { spec, label, name } = renameState({ ...NAMED, initial_state: 'flight' }, PRESET, 'flight', 'airborne');
  assert.equal(name, 'airborne');
  assert.equal(label, 'rename state flight to airborne');
  assert.deepEqual(names(spec), ['airborne', 'touchdown', 'compression', 'thrust']);
  assert.equal(spec.graph.initial, 'airborne');
  assert.equal(spec.initial_state, 'airborne');
  const targets = spec.graph.states.flatMap((s) => s.transitions.map((t) => t.to));
  assert.deepEqual(targets, ['touchdown', 'compression', 'thrust', 'airborne', 'airborne']);
  assert.ok(!JSON.stringify(spec.graph).includes('"flight"'), 'no transition names the old state');
  // Conditions and laws are not names of states: left as they are.
  assert.equal(spec.graph.states[0].transitions[0].set.stance_start, 't');
  refused(() => renameState(INLINE, null, 'flight', 'thrust'), /there is a state thrust already/);
  refused(() => renameState(INLINE, null, 'flight', 'flight'), /called flight already/);
  refused(() => renameState(INLINE, null, 'flight', ''), /needs a name/);
  refused(() => renameState(INLINE, null, 'flight', 'with-dash'), /not a state name/);
});

test('a transition added goes last (or first), to an existing state with a condition; removed by its place', () => {
  const { spec: added, label } = addTransition(INLINE, null, 'flight', 'thrust', ' t >= 0.6 ');
  assert.equal(label, 'add transition flight → thrust');
  assert.deepEqual(added.graph.states[0].transitions, [HOPPER.states[0].transitions[0], { to: 'thrust', condition: 't >= 0.6' }]);
  const first = addTransition(INLINE, null, 'thrust', 'thrust', 'time > 0.1', { first: true }).spec;
  assert.deepEqual(first.graph.states[3].transitions[0], { to: 'thrust', condition: 'time > 0.1' }); // a self-loop, tried first
  refused(() => addTransition(INLINE, null, 'flight', 'nowhere', 'true'), /a transition to nothing: nowhere is not a state/);
  refused(() => addTransition(INLINE, null, 'flight', '', 'true'), /a transition to nothing/);
  refused(() => addTransition(INLINE, null, 'flight', 'thrust', '  '), /needs a condition/);
  refused(() => addTransition(INLINE, null, 'ghost', 'thrust', 'true'), /no state ghost/);
  const removed = removeTransition(INLINE, null, 'compression', 0);
  assert.equal(removed.label, 'remove transition compression → thrust');
  assert.deepEqual(removed.spec.graph.states[2].transitions, [{ to: 'flight', condition: 'not contact(foot)' }]);
  refused(() => removeTransition(INLINE, null, 'touchdown', 3), /no transition 4/);
  assert.equal(JSON.stringify(HOPPER), FROZEN);
});

test('laws added and removed; the types and defaults are the schema\'s, the names the model\'s', () => {
  const hopper = modelNames(HOPPER_MODEL);
  assert.deepEqual(hopper, { joint: ['hip', 'leg'], ball: [], point: ['foot'], body: ['body', 'leg_upper', 'leg_lower'], parent: { hip: 'body', leg: 'leg_upper' } });
  const choices = lawChoices(SCHEMA, hopper, HOPPER.states[0].laws);
  assert.deepEqual(choices.map((c) => c.type), ['pd', 'thrust', 'attitude', 'ball_pd']);
  const byType = Object.fromEntries(choices.map((c) => [c.type, c]));
  // Every number with a default, a required number without one at 0; the enum and the null object left to the server.
  assert.deepEqual(byType.pd.law, { type: 'pd', joint: 'hip', target: 0, kp: 300, kd: 30 }); // leg is driven already: hip
  assert.deepEqual(byType.thrust.law, { type: 'thrust', joint: 'hip', force: 0 });
  assert.deepEqual(byType.attitude.law, { type: 'attitude', body: 'body', joint: 'hip', target: 0, kp: 300, kd: 30 }); // the joint's parent
  assert.equal(byType.pd.missing, null);
  assert.match(byType.ball_pd.missing, /no actuated ball joint/); // a planar model has none
  assert.equal(lawChoices(null, hopper).length, 0);
  const { spec, label } = addLaw(NAMED, PRESET, 'touchdown', byType.pd.law);
  assert.equal(label, 'add pd hip in touchdown');
  assert.deepEqual(spec.graph.states[1].laws, [{ type: 'pd', joint: 'hip', target: 0, kp: 300, kd: 30 }]);
  const gone = removeLaw(INLINE, null, 'thrust', 1);
  assert.equal(gone.label, 'remove thrust leg from thrust');
  assert.deepEqual(gone.spec.graph.states[3].laws, [HOPPER.states[3].laws[0]]);
  refused(() => removeLaw(INLINE, null, 'touchdown', 0), /touchdown has no law 1/);
  refused(() => addLaw(INLINE, null, 'touchdown', {}), /type of law/);
  // A ball joint, all three axes actuated, is a ball; one axis is not enough.
  const spatial = modelNames({ bodies: [{ name: 'pelvis', joint: { name: 'root', type: 'free' } }, { name: 'thigh', parent: 'pelvis', joint: { name: 'hip', type: 'ball' } }, { name: 'arm', parent: 'pelvis', joint: { name: 'shoulder', type: 'ball' } }],
    actuators: [0, 1, 2].map((dof) => ({ joint: 'hip', dof })).concat([{ joint: 'shoulder', dof: 0 }]) });
  assert.deepEqual(spatial.ball, ['hip']);
  assert.deepEqual(spatial.joint, []);
  assert.equal(lawChoices(SCHEMA, spatial).find((c) => c.type === 'ball_pd').law.joint, 'hip');
  // Without the model: the names the graph's laws and conditions use.
  const own = namesInGraph(HOPPER);
  assert.deepEqual(own.joint.sort(), ['hip', 'leg']);
  assert.deepEqual(own.point, ['foot']);
  assert.deepEqual(nameChoices(hopper, 'pd', 'joint', 'leg'), ['hip', 'leg']);
  assert.deepEqual(nameChoices(hopper, 'pd', 'joint', 'knee'), ['knee', 'hip', 'leg']);
});

test('the layout stays legible as states and arrows are added: no box or label covers another', () => {
  let spec = INLINE;
  const check = (s) => {
    const states = s.graph.states.map((x) => x.name);
    const edges = s.graph.states.flatMap((x) => x.transitions.map((t) => ({ source: x.name, target: t.to, condition: t.condition })));
    const lay = layoutGraph(states, edges);
    const boxes = lay.nodes;
    const labels = lay.edges.map((e) => labelBox(e.label));
    boxes.forEach((a, i) => boxes.forEach((b, j) => { if (j > i) assert.ok(!boxesOverlap(a, b, 8), `${a.name} and ${b.name}`); }));
    labels.forEach((l, i) => {
      for (const n of boxes) assert.ok(!boxesOverlap(l, n), `the label of ${lay.edges[i].condition} is clear of ${n.name} (${states.length} states)`);
      labels.forEach((m, j) => { if (j > i) assert.ok(!boxesOverlap(l, m), `labels ${i} and ${j} apart (${states.length} states)`); });
    });
    return lay;
  };
  check(spec);
  for (const [name, from, condition] of [['hold', 'flight', 't >= 0.6'], ['settle', 'hold', 'time > 0.5'], ['recover', 'settle', 'contact(foot) and time > 1'], ['again', 'recover', 'not contact(foot)']]) {
    spec = addState(spec, null, name).spec;
    spec = addTransition(spec, null, from, name, condition).spec;
    spec = addTransition(spec, null, name, 'flight', 'time >= 2').spec;
    check(spec);
  }
  // And back down: fewer states, a smaller picture.
  const big = layoutGraph(spec.graph.states.map((s) => s.name), []).radius;
  const small = layoutGraph(INLINE.graph.states.map((s) => s.name), []).radius;
  assert.ok(small < big);
});

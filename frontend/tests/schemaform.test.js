// JSON schema -> form model: every shape pydantic writes, defaults inside the bounds, typed
// text read back, and the server's 422 details placed on the fields the form shows.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { childNode, defaultSpec, defaultValue, formModel, hasField, nodeAt, parseField, placeErrors, unitOf } from '../src/schemaform.js';
import { HOP_SCHEMA, PARTICLE_SCHEMA } from './fixtures.js';

test('the particle schema becomes one field per property, with bounds and units', () => {
  const m = formModel(PARTICLE_SCHEMA);
  assert.equal(m.type, 'object');
  const byKey = Object.fromEntries(m.fields.map((f) => [f.key, f]));
  assert.deepEqual(Object.keys(byKey), ['kind', 'mass', 'start', 'end', 'duration', 'steps', 'rest_at_ends', 'gravity', 'solver', 'max_force']);
  assert.equal(byKey.kind.type, 'const');
  assert.equal(byKey.kind.value, 'particle');
  assert.equal(byKey.kind.required, true);
  assert.deepEqual([byKey.mass.type, byKey.mass.min, byKey.mass.minExclusive, byKey.mass.max, byKey.mass.unit], ['number', 0, true, 1e6, 'kg']);
  assert.equal(byKey.steps.type, 'integer');
  assert.equal(byKey.steps.min, 3);
  assert.equal(byKey.rest_at_ends.type, 'boolean');
  assert.equal(byKey.rest_at_ends.label, 'rest at ends');
  assert.deepEqual(byKey.solver.options, ['ipopt', 'seed-sqp']);
  // anyOf [number, null]: the number field, switched off by null
  assert.equal(byKey.max_force.type, 'number');
  assert.equal(byKey.max_force.nullable, true);
  assert.equal(byKey.max_force.minExclusive, true);
  assert.equal(byKey.gravity.unit, 'm/s^2');
});

test('the default spec is every field at its schema default', () => {
  assert.deepEqual(defaultSpec(PARTICLE_SCHEMA), {
    kind: 'particle', mass: 1, start: 0, end: 1, duration: 1, steps: 100, rest_at_ends: true, gravity: 0, solver: 'ipopt', max_force: null,
  });
});

test('$ref, enums by $ref, nullable objects, lists, tuples and unions become the right nodes', () => {
  const m = formModel(HOP_SCHEMA);
  const f = (k) => m.fields.find((x) => x.key === k);
  assert.equal(f('target').type, 'object');
  assert.deepEqual(f('target').fields.map((x) => [x.key, x.required]), [['x', true], ['y', false]]);
  assert.deepEqual([f('target').fields[0].min, f('target').fields[0].max, f('target').fields[0].unit], [-3, 3, 'm']);
  assert.equal(f('mode').type, 'enum');
  assert.deepEqual(f('mode').options, ['a', 'b']);
  assert.equal(f('mode').default, 'a'); // the referring schema's default wins over the definition's
  assert.equal(f('obstacle').type, 'object');
  assert.equal(f('obstacle').nullable, true);
  assert.equal(f('phases').type, 'array');
  assert.equal(f('phases').minItems, 1);
  assert.deepEqual(f('phases').items.fields.map((x) => x.key), ['name', 'duration']);
  assert.equal(f('phases').items.fields[1].nullable, true);
  assert.equal(f('phases').items.fields[1].max, 2);
  assert.equal(f('keyframes').items.fields[1].type, 'coords'); // dict[str, float] by coordinate: rows of the model
  assert.equal(f('keyframes').items.fields[1].values.type, 'number');
  assert.equal(f('weights').items.type, 'number');
  assert.deepEqual(f('origin').prefix.map((x) => x.label), ['x', 'y', 'z']); // the places the server names
  assert.equal(f('model').type, 'modelref'); // str | object: a name picked, an inline model as JSON text
  assert.equal(f('n').type, 'integer');
  assert.ok(hasField(HOP_SCHEMA, 'warm_start'));
  assert.ok(!hasField(PARTICLE_SCHEMA, 'warm_start'));
});

test('nodes are found by the paths 422s and handles use, through list indices and dict keys', () => {
  const m = formModel(HOP_SCHEMA);
  assert.equal(nodeAt(m, 'target.x').min, -3);
  assert.equal(nodeAt(m, 'phases.2.duration').max, 2);
  assert.equal(nodeAt(m, 'keyframes.0.pose.knee').type, 'number');
  assert.equal(nodeAt(m, 'origin.1').type, 'number');
  assert.equal(nodeAt(m, 'target.z'), undefined);
  assert.equal(childNode(nodeAt(m, 'phases'), 0).label, 'phases 1');
});

test('a required object without a default starts inside its bounds; a list at its minimum length', () => {
  const spec = defaultSpec(HOP_SCHEMA);
  assert.equal(spec.kind, 'hop');
  assert.deepEqual(spec.target, { x: 0, y: 0 });
  assert.deepEqual(spec.phases, [{ name: 'stance', duration: 0.3 }]);
  assert.deepEqual(spec.keyframes, []);
  assert.deepEqual(spec.origin, [0, 0, 0]);
  assert.equal(spec.obstacle, null);
  assert.equal(spec.n, 3);
  const s = defaultSpec({ type: 'object', properties: { k: { type: 'number', exclusiveMinimum: 2, maximum: 5 }, i: { type: 'integer', minimum: 7 } }, required: ['k', 'i'] });
  assert.ok(s.k > 2 && s.k <= 5, String(s.k));
  assert.equal(s.i, 7);
});

test('typed text is read as the field needs it, or refused in words', () => {
  const m = formModel(HOP_SCHEMA);
  assert.deepEqual(parseField(nodeAt(m, 'n'), ' 4 '), { value: 4 });
  assert.match(parseField(nodeAt(m, 'n'), '4.5').error, /whole number/);
  assert.match(parseField(nodeAt(m, 'target.x'), 'far').error, /not a number/);
  assert.match(parseField(nodeAt(m, 'target.x'), '').error, /enter a number/);
  assert.deepEqual(parseField(nodeAt(m, 'phases.0.duration'), ''), { value: null }); // nullable: empty is null
  assert.deepEqual(parseField(nodeAt(m, 'weights'), '1, 2.5 ;3'), { value: [1, 2.5, 3] });
  assert.match(parseField(nodeAt(m, 'weights'), '1, x').error, /"x" is not a number/);
  assert.deepEqual(parseField(nodeAt(m, 'model'), '"hopper"'), { value: 'hopper' });
  assert.match(parseField(nodeAt(m, 'model'), '{bad').error, /not valid JSON/);
  // Bounds are the server's to judge: the form sends -5 and shows the 422.
  assert.deepEqual(parseField(nodeAt(m, 'target.x'), '-5'), { value: -5 });
});

test('422 details land on the deepest field shown on their path', () => {
  const shown = ['mass', 'target', 'target.x', 'phases', 'phases.0', 'phases.0.duration', 'obstacle'];
  const { byPath, unplaced } = placeErrors([
    { loc: ['mass'], field: 'mass', msg: 'must be greater than 0 (got -1.0)', type: 'greater_than' },
    { loc: ['target', 'x'], field: 'target.x', msg: 'must be less than or equal to 3', type: 'less_than_equal' },
    { loc: ['phases', 0, 'duration'], field: 'phases.0.duration', msg: 'must be greater than 0', type: 'greater_than' },
    { loc: ['obstacle', 'Target', 'x'], field: 'obstacle.Target.x', msg: 'this field is required', type: 'missing' },
    { loc: ['teleport'], field: 'teleport', msg: 'is not a field of this spec', type: 'extra_forbidden' },
    { loc: [], field: '', msg: 'the request body is not valid JSON', type: 'json_invalid' },
  ], shown);
  assert.deepEqual(Object.fromEntries(byPath), {
    mass: ['must be greater than 0 (got -1.0)'],
    'target.x': ['must be less than or equal to 3'],
    'phases.0.duration': ['must be greater than 0'],
    obstacle: ['this field is required'],
  });
  assert.deepEqual(unplaced, ['teleport: is not a field of this spec', 'the request body is not valid JSON']);
});

test('units are read from the end of a description', () => {
  assert.equal(unitOf('particle mass (kg)'), 'kg');
  assert.equal(unitOf('bound on |f_i| (N); ipopt only'), '');
  assert.equal(unitOf('number of time samples n'), '');
  assert.equal(unitOf('time to go from A to B (s).'), 's');
});

test('references that point nowhere or loop are refused with a sentence', () => {
  assert.throws(() => formModel({ type: 'object', properties: { a: { $ref: '#/$defs/Nope' } } }), /points nowhere/);
  const loop = { $defs: { A: { $ref: '#/$defs/B' }, B: { $ref: '#/$defs/A' } }, type: 'object', properties: { a: { $ref: '#/$defs/A' } } };
  assert.throws(() => formModel(loop), /loop/);
  // A recursive (tree) schema stops as JSON text instead of recursing forever.
  const tree = { $defs: { N: { type: 'object', properties: { child: { anyOf: [{ $ref: '#/$defs/N' }, { type: 'null' }] } } } }, type: 'object', properties: { root: { $ref: '#/$defs/N' } } };
  let node = formModel(tree).fields[0];
  let depth = 0;
  while (node.type === 'object') { node = node.fields[0]; depth++; }
  assert.equal(node.type, 'json');
  assert.ok(depth > 3);
});

test('a number-or-name field (a constraint\'s `at`, a law\'s gain) is one text field read as a number when it is one', () => {
  const schema = { type: 'object', properties: {
    at: { anyOf: [{ type: 'string', minLength: 1, maxLength: 80 }, { type: 'number', minimum: 0, maximum: 10000 }], description: 'time (s) or an event' },
    kp: { anyOf: [{ type: 'number' }, { type: 'string' }], default: 300 },
  } };
  const m = formModel(schema);
  const at = m.fields.find((f) => f.key === 'at');
  assert.deepEqual([at.type, at.min, at.max], ['numtext', 0, 10000]);
  assert.deepEqual(parseField(at, ' 0.5 '), { value: 0.5 });
  assert.deepEqual(parseField(at, 'touchdown'), { value: 'touchdown' });
  assert.ok(parseField(at, '').error);
  const kp = m.fields.find((f) => f.key === 'kp');
  assert.deepEqual([kp.type, defaultValue(kp)], ['numtext', 300]);
  assert.deepEqual(parseField(kp, 'kp_gain * 2'), { value: 'kp_gain * 2' });
});

// The form's new pieces, pure: coordinate maps as rows of the model (ranges, units, defaults, set
// and clear), unions of item shapes with a picker, a model by name, new list items, and which
// model a field belongs to.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { coordinateRows, mapRows, modelNameFor, presetModel, setCoordinate } from '../src/coordfields.js';
import { formModel, nodeAt, defaultValue } from '../src/schemaform.js';
import { itemSummary, newItem } from '../src/formitems.js';

// GET /api/models/{name}/coordinates of the hopper with a ball neck added (its coordinates as the
// server declares them: tests/api/test_models_api.py checks the server's side).
const c = (name, kind, unit, lower, upper, limited = false, neutral = 0) => ({ name, joint: name.replace(/_(x|y|theta|q[wxyz]|w[xyz])$/, ''), kind, unit, lower, upper, limited, neutral });
const HOPPER = {
  model: 'hopper',
  coordinates: [c('base_x', 'length', 'm', -2, 2), c('base_y', 'length', 'm', -2, 2), c('base_theta', 'angle', 'rad', -Math.PI, Math.PI),
    c('hip', 'angle', 'rad', -1, 1, true), c('leg', 'length', 'm', -0.15, 0.1, true),
    c('neck_qw', 'quaternion', '', -1, 1, false, 1), c('neck_qx', 'quaternion', '', -1, 1), c('neck_qy', 'quaternion', '', -1, 1), c('neck_qz', 'quaternion', '', -1, 1)],
  velocities: [c('base_x', 'length', 'm/s', -10, 10), c('base_y', 'length', 'm/s', -10, 10), c('base_theta', 'angle', 'rad/s', -10, 10),
    c('hip', 'angle', 'rad/s', -10, 10), c('leg', 'length', 'm/s', -10, 10),
    c('neck_wx', 'angle', 'rad/s', -10, 10), c('neck_wy', 'angle', 'rad/s', -10, 10), c('neck_wz', 'angle', 'rad/s', -10, 10)],
};

const Q0 = { anyOf: [{ additionalProperties: { type: 'number' }, type: 'object' }, { items: { type: 'number' }, type: 'array' }, { type: 'null' }], default: null, description: 'initial coordinates (m, rad)', 'x-coordinates': 'q' };
const SCHEMA = {
  type: 'object', required: ['kind'],
  properties: {
    kind: { const: 'demo' },
    model: { anyOf: [{ type: 'string' }, { $ref: '#/$defs/Model' }], default: 'hopper' },
    q0: Q0,
    v0: { ...Q0, description: 'initial velocities (m/s, rad/s)', 'x-coordinates': 'v' },
    constraints: { type: 'array', items: { discriminator: { propertyName: 'type' }, oneOf: [{ $ref: '#/$defs/Pose' }, { $ref: '#/$defs/Point' }] } },
  },
  $defs: {
    Model: { type: 'object', properties: { bodies: { type: 'array', items: { type: 'object' } } } },
    Pose: { type: 'object', required: ['type', 'at'], properties: { type: { const: 'pose' }, at: { type: 'string', default: 'start' }, q: { type: 'object', additionalProperties: { type: 'number', minimum: -10, maximum: 10 }, 'x-coordinates': 'q' } } },
    Point: { type: 'object', required: ['type', 'body'], properties: { type: { const: 'point' }, name: { type: 'string' }, body: { type: 'string' }, point: { type: 'array', prefixItems: [{ type: 'number' }, { type: 'number' }, { type: 'number' }], default: [0, 0, 0] } } },
  },
};

test("the declared coordinates become rows in the server's order, with its ranges, units and neutral values", () => {
  const q = coordinateRows(HOPPER);
  assert.deepEqual(q.map((r) => r.name), ['base_x', 'base_y', 'base_theta', 'hip', 'leg', 'neck_qw', 'neck_qx', 'neck_qy', 'neck_qz']);
  const by = Object.fromEntries(q.map((r) => [r.name, r]));
  assert.deepEqual([by.base_x.min, by.base_x.max, by.base_x.unit], [-2, 2, 'm']);
  assert.deepEqual([by.base_theta.min, by.base_theta.max, by.base_theta.unit], [-3.141593, 3.141593, 'rad']);
  assert.deepEqual([by.hip.min, by.hip.max, by.hip.step], [-1, 1, 0.01]); // the joint's limits, 200 slider steps
  assert.deepEqual([by.leg.min, by.leg.max, by.leg.unit], [-0.15, 0.1, 'm']);
  assert.deepEqual([by.neck_qw.neutral, by.neck_qx.neutral, by.neck_qw.unit], [1, 0, '']);
  const v = coordinateRows(HOPPER, { rate: true });
  assert.deepEqual(v.map((r) => r.name), ['base_x', 'base_y', 'base_theta', 'hip', 'leg', 'neck_wx', 'neck_wy', 'neck_wz']);
  assert.deepEqual([v[0].unit, v[2].unit, v[3].min, v[3].max, v[5].unit], ['m/s', 'rad/s', -10, 10, 'rad/s']);
});

test('a map shows its values on the rows, names outside the model too; a list maps by place', () => {
  const rows = mapRows(HOPPER, { base_y: 0.8, wrist: 0.1 });
  assert.equal(rows.find((r) => r.name === 'base_y').value, 0.8);
  assert.equal(rows.find((r) => r.name === 'hip').value, undefined);
  assert.equal(rows.at(-1).name, 'wrist');
  assert.ok(rows.at(-1).guessed);
  assert.deepEqual(mapRows(HOPPER, [0, 0.9, 0.1]).slice(0, 4).map((r) => r.value), [0, 0.9, 0.1, undefined]);
});

test('setting a coordinate adds it, clearing removes it; a list stays a list; an emptied nullable map is null', () => {
  const rows = coordinateRows(HOPPER);
  assert.deepEqual(setCoordinate({ base_y: 0.8 }, rows, 3, 0.5), { base_y: 0.8, hip: 0.5 });
  assert.deepEqual(setCoordinate({ base_y: 0.8, hip: 0.5 }, rows, 3, null), { base_y: 0.8 });
  assert.equal(setCoordinate({ base_y: 0.8 }, rows, 1, null, { nullable: true }), null);
  assert.deepEqual(setCoordinate({ base_y: 0.8 }, rows, 1, null), {});
  assert.deepEqual(setCoordinate(null, rows, 3, 0.2, { nullable: true }), { hip: 0.2 });
  assert.deepEqual(setCoordinate([1.2, -0.6], rows, 3, 0.4), [1.2, -0.6, 0, 0.4]);
  assert.deepEqual(setCoordinate([1.2, -0.6], rows, 0, null), [0, -0.6]);
});

test('q0, v0 and a pose dict are coordinate maps; a discriminated union is shapes; a model is by name', () => {
  const m = formModel(SCHEMA);
  assert.deepEqual([nodeAt(m, 'q0').type, nodeAt(m, 'q0').rate, nodeAt(m, 'q0').acceptsList, nodeAt(m, 'q0').nullable], ['coords', false, true, true]);
  assert.equal(nodeAt(m, 'v0').rate, true);
  // a map the server does not declare as coordinates is not taken for one by its name or description
  const axes = formModel({ type: 'object', properties: { q0: { ...Q0, 'x-coordinates': undefined }, position: { type: 'object', additionalProperties: { type: 'number' }, description: 'world axis -> coordinate (m)' } } });
  assert.deepEqual([nodeAt(axes, 'q0').type, nodeAt(axes, 'position').type], ['json', 'object']);
  assert.equal(nodeAt(m, 'model').type, 'modelref');
  const c = nodeAt(m, 'constraints').items;
  assert.equal(c.type, 'variant');
  assert.equal(c.tag, 'type');
  assert.deepEqual(c.variants.map((v) => v.value), ['pose', 'point']);
  const spec = { constraints: [{ type: 'point', body: 'foot' }, { type: 'pose', at: 'end', q: {} }] };
  assert.equal(nodeAt(m, 'constraints.1.q', spec).type, 'coords');
  assert.equal(nodeAt(m, 'constraints.1.q', spec).values.max, 10);
  assert.deepEqual(nodeAt(m, 'constraints.0.point', spec).prefix.map((x) => x.label), ['0', '1', '2']); // untitled places: by index
  assert.equal(nodeAt(m, 'constraints.0.q', spec), undefined); // a point constraint has no q
  assert.equal(nodeAt(m, 'constraints.0.q').type, 'coords'); // without the spec: the first shape with it
  assert.deepEqual(defaultValue(c), { type: 'pose', at: 'start', q: {} });
});

test('a new list item comes from the picked shape, with a unique name and a model where needed', () => {
  const m = formModel(SCHEMA);
  const list = nodeAt(m, 'constraints');
  assert.deepEqual(newItem(list, [], { variant: 'point' }), { type: 'point', name: 'point_1', body: '', point: [0, 0, 0] });
  assert.equal(newItem(list, [{ name: 'point_2' }], { variant: 'point' }).name, 'point_3');
  assert.deepEqual(newItem(list, [], {}), { type: 'pose', at: 'start', q: {} });
  const figures = { key: 'objects', items: { type: 'object', fields: [{ key: 'name', type: 'string', required: true }, { key: 'model', type: 'modelref', first: { type: 'string' } }] } };
  assert.deepEqual(newItem(figures, [{ name: 'arm', model: 'double_pendulum' }]), { name: 'objects_2', model: 'double_pendulum' });
  assert.deepEqual(newItem(figures, [], { models: ['pendulum'] }), { name: 'objects_1', model: 'pendulum' });
  assert.equal(itemSummary(list.items, { type: 'pose', name: 'hanging', at: 'start' }), 'pose · hanging');
  assert.equal(itemSummary(list.items, { type: 'point', body: 'foot' }), 'point');
});

test("a field's model: the enclosing item's, the spec's, or a control graph preset's", () => {
  const presets = [{ name: 'raibert_hopper', model: 'raibert_hopper' }];
  assert.equal(modelNameFor({ model: 'luxo' }, 'q0'), 'luxo');
  assert.equal(modelNameFor({ model: 'luxo', constraints: [{ q: {} }] }, 'constraints.0.q'), 'luxo');
  assert.equal(modelNameFor({ objects: [{ model: 'arm2' }, { model: 'double_pendulum' }] }, 'objects.1.q0'), 'double_pendulum');
  assert.equal(modelNameFor({ model: { bodies: [] } }, 'q0'), null); // inline
  assert.equal(modelNameFor({ graph: 'raibert_hopper' }, 'q0', presets), 'raibert_hopper');
  assert.equal(presetModel({ graph: { states: [] } }, presets), null);
});

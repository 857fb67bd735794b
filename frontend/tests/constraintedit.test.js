// The constraints panel's pure part (constraintedit.js) and the pose sliders' reading of a spec's
// pose constraints (poses.js). The schema is a spacetime spec's, cut down to the shapes used, as
// pydantic writes it (tests/browser/test_frontend_logic.py runs the same builders on the server's
// own schema and has the server validate what they build).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formModel } from '../src/schemaform.js';
import {
  buildConstraint, constraintRows, constraintSchema, coordinatesAt, movingAxes, obstacleBoxes, obstacleConstraint, offers,
  pointConstraint, pointTrack, poseConstraint, snapToKnot, uniqueName, withConstraint, withoutConstraint,
} from '../src/constraintedit.js';
import { findPoses, poseValue, sliderRange } from '../src/poses.js';

const EVENT = { anyOf: [{ type: 'string', minLength: 1, maxLength: 80 }, { type: 'number', minimum: 0, maximum: 10000 }], title: 'At' };
const NAME = { anyOf: [{ type: 'string', maxLength: 80 }, { type: 'null' }], default: null, title: 'Name' };
const COORDS = (x) => ({ additionalProperties: { type: 'number', minimum: -10000, maximum: 10000 }, type: 'object', 'x-coordinates': x });
const XYZ = { additionalProperties: { type: 'number' }, propertyNames: { enum: ['x', 'y', 'z'] }, type: 'object', default: {} };
export const SPACETIME = {
  $defs: {
    PoseConstraint: {
      additionalProperties: false, type: 'object', required: ['type', 'at'],
      properties: { name: NAME, type: { const: 'pose', type: 'string' }, elastic: { type: 'boolean', default: false }, at: EVENT, q: COORDS('q'), v: COORDS('v') },
    },
    PointConstraint: {
      additionalProperties: false, type: 'object', required: ['type', 'body', 'at'],
      properties: {
        name: NAME, type: { const: 'point', type: 'string' }, body: { type: 'string' },
        point: { type: 'array', default: [0, 0, 0], prefixItems: [{ type: 'number', title: 'x' }, { type: 'number', title: 'y' }, { type: 'number', title: 'z' }] },
        at: EVENT, position: XYZ, velocity: XYZ,
      },
    },
    TorqueLimits: { additionalProperties: false, type: 'object', required: ['type'], properties: { name: NAME, type: { const: 'torque_limits', type: 'string' }, scale: { type: 'number', default: 1 } } },
  },
  type: 'object', required: ['kind', 'model', 'phases'],
  properties: {
    kind: { const: 'spacetime', type: 'string' },
    model: { type: 'string' },
    phases: { type: 'array', items: { type: 'object', properties: { name: { type: 'string' }, steps: { type: 'integer' }, duration: { anyOf: [{ type: 'number' }, { type: 'null' }] } } } },
    constraints: {
      type: 'array', maxItems: 200,
      items: { discriminator: { propertyName: 'type' }, oneOf: [{ $ref: '#/$defs/PoseConstraint' }, { $ref: '#/$defs/PointConstraint' }, { $ref: '#/$defs/TorqueLimits' }] },
    },
  },
};
const MODEL = formModel(SPACETIME);
const SCHEMA = constraintSchema(MODEL);
const SPEC = {
  kind: 'spacetime', model: 'pendulum', phases: [{ name: 'swing', steps: 20, duration: 2 }],
  constraints: [
    { type: 'pose', name: 'hanging', at: 'start', q: { hinge: 0 } },
    { type: 'pose', name: 'up', at: 'end', q: { hinge: 3.14159 } },
    { type: 'torque_limits' },
  ],
};
// hinge = t (rad) over 2 s; a bob 1 m out on the rod, turning about z
const MOTION = {
  kind: 'spacetime', times: [0, 0.5, 1, 1.5, 2],
  coordinates: { hinge: [0, 0.5, 1, 1.5, 2], root_qw: [1, 1, 1, 1, 1] },
  bodies: { bob: { position: [0, 0.5, 1, 1.5, 2].map((a) => [Math.sin(a), -Math.cos(a), 0]), quaternion: [0, 0.5, 1, 1.5, 2].map((a) => [Math.cos(a / 2), 0, 0, Math.sin(a / 2)]) } },
  violated_constraints: [{ name: 'up q.hinge', time: 2, size: 0.31 }, { name: 'up v.hinge', time: 2, size: 0.02 }, { name: 'hanging2 q.hinge', time: 0, size: 9 }],
};

test('the constraint shapes come from the schema; a kind without a constraint list has none', () => {
  assert.deepEqual([...SCHEMA.variants.keys()], ['pose', 'point', 'torque_limits']);
  assert.equal(SCHEMA.tag, 'type');
  assert.ok(offers(SCHEMA, 'pose', ['at', 'q']));
  assert.ok(!offers(SCHEMA, 'obstacle'));
  assert.ok(!offers(SCHEMA, 'pose', ['height']));
  assert.equal(constraintSchema(formModel({ type: 'object', properties: { kind: { const: 'particle' } } })), null);
});

test('a constraint is built only of fields its shape declares, required ones defaulted', () => {
  assert.deepEqual(buildConstraint(SCHEMA, 'torque_limits', { scale: 0.5 }), { type: 'torque_limits', scale: 0.5 });
  assert.throws(() => buildConstraint(SCHEMA, 'pose', { at: 1, height: 2 }), /no field height/);
  assert.throws(() => buildConstraint(SCHEMA, 'obstacle', {}), /no obstacle/);
  const point = buildConstraint(SCHEMA, 'point', { at: 1 });
  assert.deepEqual(Object.keys(point), ['type', 'at', 'body']); // body required: its default (an empty name)
});

test('rows: name (or type and number), type, time, and what the solve missed in words', () => {
  const rows = constraintRows(SPEC, MOTION);
  assert.deepEqual(rows.map((r) => [r.name, r.type, r.time, r.violated]), [
    ['hanging', 'pose', 0, false], ['up', 'pose', 2, true], ['torque_limits 1', 'torque_limits', null, false]]);
  assert.equal(rows[1].missed, 'missed: up q.hinge by 0.31 at t = 2.000 s, up v.hinge by 0.02 at t = 2.000 s');
  assert.equal(rows[0].missed, ''); // "hanging2 ..." is another constraint's row
  // without a motion, the end is the phases' total duration
  assert.equal(constraintRows(SPEC, null)[1].time, 2);
  assert.deepEqual(constraintRows({ kind: 'x' }, null), []);
});

test('a pose at the playhead: the nearest knot, the figure\'s whole pose there, a fresh name', () => {
  assert.equal(snapToKnot(SPEC, 1.04), 1);
  assert.equal(snapToKnot(SPEC, 1.06), 1.1);
  assert.equal(snapToKnot(SPEC, 5), 2);
  assert.equal(snapToKnot({ phases: [{ steps: 2, duration: 1 }, { steps: 2, min_duration: 0.5, max_duration: 1.5 }] }, 1.6), 1.5);
  assert.deepEqual(coordinatesAt(MOTION, 0.75), { hinge: 0.75, root_qw: 1 });
  const c = poseConstraint(SCHEMA, { spec: SPEC, motion: MOTION, time: 1.04 });
  assert.deepEqual(c, { type: 'pose', name: 'pose @ 1.000', at: 1, q: { hinge: 1, root_qw: 1 } });
  const again = poseConstraint(SCHEMA, { spec: { ...SPEC, constraints: withConstraint(SPEC.constraints, c) }, motion: MOTION, time: 1 });
  assert.equal(again.name, 'pose @ 1.000 2');
  assert.throws(() => poseConstraint(SCHEMA, { spec: SPEC, motion: { times: [0, 1], coordinates: {} }, time: 0 }), /solve once/);
  assert.equal(uniqueName([{ type: 'pose' }], 'pose'), 'pose 2'); // an unnamed constraint's rows are named by its type
});

test('a point target: the point clicked, where it is now, on the axes it moves along', () => {
  const track = pointTrack(MOTION, 'bob', [0, -0.06, 0.05]);
  assert.equal(track.length, 5);
  // at hinge = 1 rad the body frame is turned 1 rad about z
  const [x, y, z] = track[2];
  assert.ok(Math.abs(x - (Math.sin(1) + 0.06 * Math.sin(1))) < 1e-12 && Math.abs(y + Math.cos(1) * 1.06) < 1e-12 && Math.abs(z - 0.05) < 1e-12);
  assert.deepEqual(movingAxes(track), ['x', 'y']);
  assert.deepEqual(movingAxes([[1, 2, 3], [1, 2, 3]]), ['x', 'y', 'z']); // a body that never moves: all three
  const c = pointConstraint(SCHEMA, { spec: SPEC, motion: MOTION, time: 0.98, body: 'bob', offset: [0, -0.06, 0.05], world: [x, y, z] });
  assert.deepEqual(c, { type: 'point', name: 'bob @ 1.000', body: 'bob', point: [0, -0.06, 0.05], at: 1, position: { x: Number(x.toFixed(4)), y: Number(y.toFixed(4)) } });
});

test('an obstacle box centred where the floor was clicked; boxes to draw; add and remove', () => {
  const schema = constraintSchema(formModel({
    ...SPACETIME,
    $defs: { ...SPACETIME.$defs, Obstacle: { type: 'object', required: ['type', 'x_min', 'x_max', 'height'], properties: { name: NAME, type: { const: 'obstacle', type: 'string' }, x_min: { type: 'number' }, x_max: { type: 'number' }, height: { type: 'number', minimum: 0 } } } },
    properties: { ...SPACETIME.properties, constraints: { type: 'array', items: { discriminator: { propertyName: 'type' }, oneOf: [{ $ref: '#/$defs/PoseConstraint' }, { $ref: '#/$defs/Obstacle' }] } } },
  }));
  const c = obstacleConstraint(schema, { spec: SPEC, x: 0.71234 });
  assert.deepEqual(c, { type: 'obstacle', name: 'obstacle', x_min: 0.6123, x_max: 0.8123, height: 0.1 });
  const spec = { ...SPEC, constraints: withConstraint(SPEC.constraints, c) };
  assert.deepEqual(obstacleBoxes(spec), [{ index: 3, x_min: 0.6123, x_max: 0.8123, height: 0.1 }]);
  assert.equal(SPEC.constraints.length, 3); // untouched
  assert.deepEqual(withoutConstraint(spec.constraints, 1).map((k) => k.name ?? k.type), ['hanging', 'torque_limits', 'obstacle']);
  assert.throws(() => obstacleConstraint(SCHEMA, { spec: SPEC, x: 0 }), /no obstacle/);
});

test('the pose sliders reach a spec\'s pose constraints: each one, at its time, ranged by the joint', () => {
  const poses = findPoses(MODEL, SPEC);
  assert.deepEqual(poses.map((p) => [p.label, p.path, p.time, p.event]), [
    ['hanging at start', 'constraints.0.q', 0, 'start'], ['up at end', 'constraints.1.q', null, 'end']]);
  const spec = { ...SPEC, constraints: [...SPEC.constraints, { type: 'pose', at: 1.5, q: {} }] };
  const [, up, keyed] = findPoses(MODEL, spec);
  assert.equal(keyed.label, 'pose 4 at 1.5 s');
  assert.equal(keyed.timePath, 'constraints.3.at');
  // a coordinate the constraint leaves out starts at the motion's value at its time (the end for "end")
  assert.equal(poseValue(spec, keyed, 'hinge', MOTION), 1.5);
  assert.equal(poseValue(spec, up, 'hinge', MOTION), 3.14159);
  assert.equal(poseValue({ ...spec, constraints: [{}, { type: 'pose', at: 'end', q: {} }] }, up, 'hinge', MOTION), 2);
  // the coordinate map's cap (|q| <= 1e4) is no range of motion: a turn either way, or the joint's limits
  assert.deepEqual(sliderRange(keyed, 'hinge', 1.5, null), [-Math.PI, Math.PI]);
  assert.deepEqual(sliderRange(keyed, 'hinge', 1.5, { bodies: [{ joint: { name: 'hinge', lower: -1, upper: 2 } }] }), [-1, 2]);
});

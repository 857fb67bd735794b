// Phase durations and keyframe poses found from a schema, whatever the spec calls them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formModel } from '../src/schemaform.js';
import { clampDuration, findPhases, phaseSpans } from '../src/phases.js';
import { findPoses, poseCoordinates, poseValue, sliderRange } from '../src/poses.js';
import { HOP_SCHEMA, PARTICLE_SCHEMA } from './fixtures.js';

const obj = (properties) => formModel({ type: 'object', properties });
const num = { type: 'number', exclusiveMinimum: 0 };

test('a list of phase objects with durations: labels from their names, paths per phase', () => {
  const m = formModel(HOP_SCHEMA);
  const spec = { kind: 'hop', phases: [{ name: 'stance', duration: 0.3 }, { name: 'flight', duration: null }, { name: 'stance', duration: 0.25 }] };
  const p = findPhases(m, spec);
  assert.equal(p.path, 'phases');
  assert.deepEqual(p.entries.map((e) => [e.label, e.path, e.value]), [
    ['stance', 'phases.0.duration', 0.3], ['flight', 'phases.1.duration', null], ['stance', 'phases.2.duration', 0.25]]);
  assert.deepEqual([p.entries[0].min, p.entries[0].minExclusive, p.entries[0].max], [0, true, 2]);
  assert.equal(findPhases(formModel(PARTICLE_SCHEMA), { kind: 'particle' }), null);
});

test('a list of durations, labelled by a sibling schedule; an object of durations; nested one level', () => {
  const a = obj({ phase_durations: { type: 'array', items: num }, contact_schedule: { type: 'array', items: { type: 'string' } } });
  const pa = findPhases(a, { phase_durations: [0.2, 0.5], contact_schedule: ['stance', 'flight'] });
  assert.deepEqual(pa.entries.map((e) => [e.label, e.path]), [['stance', 'phase_durations.0'], ['flight', 'phase_durations.1']]);
  const b = obj({ durations: { type: 'object', additionalProperties: num } });
  assert.deepEqual(findPhases(b, { durations: { stance: 0.3, flight: 0.4 } }).entries.map((e) => [e.label, e.path, e.value]),
    [['stance', 'durations.stance', 0.3], ['flight', 'durations.flight', 0.4]]);
  const c = obj({ timing: { type: 'object', properties: { durations: { type: 'array', items: num } } } });
  assert.equal(findPhases(c, { timing: { durations: [1, 2] } }).entries[1].path, 'timing.durations.1');
  const d = obj({ phases: { type: 'object', properties: { stance: { type: 'object', properties: { duration: num } }, flight: { type: 'object', properties: { duration: num } } } } });
  assert.deepEqual(findPhases(d, { phases: { stance: { duration: 0.3 }, flight: { duration: 0.5 } } }).entries.map((e) => e.path), ['phases.stance.duration', 'phases.flight.duration']);
});

test('phase spans: fixed durations add up; free ones share what is left', () => {
  const e = (value) => ({ value });
  assert.deepEqual(phaseSpans([e(0.3), e(0.5)], 0).map((s) => [s.start, s.end]), [[0, 0.3], [0.3, 0.8]]);
  const spans = phaseSpans([e(0.2), e(null), e(0.2)], 1);
  assert.deepEqual(spans.map((s) => [s.free, +s.duration.toFixed(9)]), [[false, 0.2], [true, 0.6], [false, 0.2]]);
  assert.equal(clampDuration({ min: 0, minExclusive: true, max: 2 }, -1), 0.01);
  assert.equal(clampDuration({ min: 0, minExclusive: true, max: 2 }, 3), 2);
  assert.equal(clampDuration({ min: 0.1, minExclusive: false, max: Infinity }, 0.31634), 0.32);
  assert.equal(clampDuration({ min: 0.05, minExclusive: true, max: 5 }, 0.05), 0.06); // above an exclusive bound
});

test('keyframe poses in a list of items with a time; coordinates from the spec and the motion', () => {
  const m = formModel(HOP_SCHEMA);
  const spec = { kind: 'hop', keyframes: [{ time: 0.4, pose: { knee: 0.5 } }, { time: 1.0, pose: {} }] };
  const poses = findPoses(m, spec);
  assert.deepEqual(poses.map((p) => [p.label, p.path, p.time, p.timePath]), [
    ['keyframes 1 at 0.4 s', 'keyframes.0.pose', 0.4, 'keyframes.0.time'], ['keyframes 2 at 1 s', 'keyframes.1.pose', 1, 'keyframes.1.time']]);
  const motion = { times: [0, 1], coordinates: { base_x: [0, 1], base_qw: [1, 1], knee: [0, 1], ankle: [0, -1] } };
  assert.deepEqual(poseCoordinates(poses[0], motion), ['knee', 'base_x', 'ankle']); // no quaternion components
  assert.equal(poseValue(spec, poses[0], 'knee', motion), 0.5);      // the spec's own value
  assert.ok(Math.abs(poseValue(spec, poses[0], 'ankle', motion) + 0.4) < 1e-12); // the motion's at t = 0.4
  assert.deepEqual(sliderRange(poses[0], 'knee', 0.5, null), [-Math.PI, Math.PI]);
  assert.deepEqual(sliderRange(poses[0], 'knee', 0.5, { bodies: [{ joint: { name: 'knee', type: 'revolute', lower: -1, upper: 2 } }] }), [-1, 2]);
  assert.deepEqual(sliderRange(poses[0], 'base_x', 0.25, null), [-0.75, 1.25]);
});

test('a pose object with fixed fields, and a spec with no poses', () => {
  const m = obj({ end_pose: { type: 'object', properties: { hip: { type: 'number', minimum: -1, maximum: 1 }, knee: { type: 'number' } } } });
  const [p] = findPoses(m, { end_pose: { hip: 0.2, knee: 0 } });
  assert.equal(p.path, 'end_pose');
  assert.deepEqual(poseCoordinates(p, null), ['hip', 'knee']);
  assert.deepEqual(sliderRange(p, 'hip', 0.2, null), [-1, 1]);
  assert.deepEqual(findPoses(formModel(PARTICLE_SCHEMA), { kind: 'particle' }), []);
});

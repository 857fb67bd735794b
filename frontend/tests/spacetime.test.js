// Control points, keyframe edits, spacetime windows, seams and ghosts: the pure parts behind the
// coordinate plot's markers, the timeline's window and a composed motion's baselines.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { controlPointCoordinates, controlPoints, eventTime, keyframeEdit, keyframeName, valueExtent } from '../src/controlpoints.js';
import { clampWindow, windowable, windowedSpec, withoutWindow } from '../src/spacewindow.js';
import { ghostMotion, ghostSeries, ghostShown, seamMarks } from '../src/composed.js';

const MOTION = {
  kind: 'spacetime',
  times: [0, 0.5, 1, 1.5, 2],
  control_points: { times: [0, 0.25, 1, 1.75, 2], phase: [0, 0, 0, 0, 0], coordinates: { hinge: [0, 0, 1.8, 3.1, 3.14], slide: [0, 1, 2, 3, 4] } },
};

test('control points are read per coordinate, in order, with an extent for the axis', () => {
  assert.deepEqual(controlPointCoordinates(MOTION), ['hinge', 'slide']);
  assert.deepEqual(controlPointCoordinates({ kind: 'particle' }), []);
  const pts = controlPoints(MOTION, 'hinge');
  assert.equal(pts.length, 5);
  assert.deepEqual(pts[2], { index: 2, time: 1, value: 1.8, phase: 0 });
  assert.deepEqual(controlPoints(MOTION, 'nothing'), []);
  assert.deepEqual(valueExtent(pts), [0, 3.14]);
  assert.equal(valueExtent([]), null);
});

const SPEC_CONSTRAINTS = [
  { type: 'pose', at: 'start', q: { hinge: 0 }, v: { hinge: 0 } },
  { type: 'pose', at: 'end', q: { hinge: 3.14159 }, v: { hinge: 0 } },
  { type: 'torque_limits' },
];

test('dropping an interior control point adds a named keyframe at its time', () => {
  const before = structuredClone(SPEC_CONSTRAINTS);
  const r = keyframeEdit(SPEC_CONSTRAINTS, { coordinate: 'hinge', time: 1.0000004, value: 1.234567, end: 2 });
  assert.equal(r.added, true);
  assert.equal(r.index, 3);
  assert.deepEqual(r.constraints[3], { type: 'pose', name: 'keyframe hinge @ 1.000', at: 1, q: { hinge: 1.2346 } });
  assert.deepEqual(SPEC_CONSTRAINTS, before); // the input is not touched
  assert.equal(keyframeName('hinge', 0.0222222), 'keyframe hinge @ 0.022');
});

test('dropping it again moves the same keyframe; other coordinates and times get their own', () => {
  const first = keyframeEdit(SPEC_CONSTRAINTS, { coordinate: 'hinge', time: 1, value: 1.2, end: 2 }).constraints;
  const again = keyframeEdit(first, { coordinate: 'hinge', time: 1.0002, value: 1.5, end: 2 });
  assert.equal(again.added, false);
  assert.equal(again.constraints.length, 4);
  assert.deepEqual(again.constraints[3].q, { hinge: 1.5 });
  assert.equal(again.constraints[3].at, 1); // the keyframe's time stays
  const other = keyframeEdit(first, { coordinate: 'slide', time: 1, value: 0.3, end: 2 });
  assert.equal(other.added, true);
  const later = keyframeEdit(first, { coordinate: 'hinge', time: 1.25, value: 2, end: 2 });
  assert.equal(later.added, true);
  // a keyframe the solver moved in time (free durations) is still found by its name
  const renamed = [...first.slice(0, 3), { ...first[3], at: 1.01 }];
  assert.equal(keyframeEdit(renamed, { coordinate: 'hinge', time: 1, value: 2, end: 2 }).added, false);
});

test('the first and last control points move the start and end poses that set that coordinate', () => {
  const start = keyframeEdit(SPEC_CONSTRAINTS, { coordinate: 'hinge', time: 0, value: 0.2, end: 2 });
  assert.equal(start.added, false);
  assert.equal(start.index, 0);
  assert.deepEqual(start.constraints[0], { type: 'pose', at: 'start', q: { hinge: 0.2 }, v: { hinge: 0 } });
  const end = keyframeEdit(SPEC_CONSTRAINTS, { coordinate: 'hinge', time: 2, value: 3, end: 2 });
  assert.equal(end.index, 1);
  assert.equal(end.constraints[1].q.hinge, 3);
  // a start pose that does not set this coordinate is left alone
  assert.equal(keyframeEdit(SPEC_CONSTRAINTS, { coordinate: 'slide', time: 0, value: 1, end: 2 }).added, true);
  assert.equal(keyframeEdit(undefined, { coordinate: 'hinge', time: 1, value: 1, end: 2 }).constraints.length, 1);
  assert.equal(eventTime('swing.start', 2), null);
});

const SCHEMA = { properties: { kind: {}, transcription: { default: 'hermite_simpson' }, solver: { default: 'ipopt' }, window: {}, warm_start: {} } };

test('a window is offered for spacetime results whose spec takes one', () => {
  const spec = { kind: 'spacetime', transcription: 'bspline' };
  const ok = { spec, schema: SCHEMA, motion: MOTION, jobId: 'job1' };
  assert.equal(windowable(ok), true);
  assert.equal(windowable({ ...ok, spec: { kind: 'spacetime' } }), true); // the schema's default transcription
  assert.equal(windowable({ ...ok, spec: { ...spec, transcription: 'finite_differences' } }), false);
  assert.equal(windowable({ ...ok, spec: { ...spec, solver: 'seed-sqp' } }), false);
  assert.equal(windowable({ ...ok, motion: { ...MOTION, kind: 'particle' } }), false);
  assert.equal(windowable({ ...ok, jobId: null }), false);
  assert.equal(windowable({ ...ok, schema: { properties: {} } }), false); // a server without windows
});

test('a window is clamped to the motion, ordered, rounded to ms, and too short is none', () => {
  const range = { start: 0, end: 2 };
  assert.deepEqual(clampWindow(1.50049, 0.4996, range), { t0: 0.5, t1: 1.5 });
  assert.deepEqual(clampWindow(-1, 3, range), { t0: 0, t1: 2 });
  assert.equal(clampWindow(1, 1.004, range), null);
});

test('a window re-solve names the job it re-solves; any other solve carries no window', () => {
  const spec = { kind: 'spacetime', window: { t0: 0, t1: 1 }, warm_start: 'old' };
  assert.deepEqual(windowedSpec(spec, { t0: 0.5, t1: 1.5 }, 'job2'), { kind: 'spacetime', window: { t0: 0.5, t1: 1.5 }, warm_start: 'job2' });
  assert.deepEqual(withoutWindow(spec), { kind: 'spacetime', warm_start: 'old' });
  const plain = { kind: 'spacetime' };
  assert.equal(withoutWindow(plain), plain);
});

const COMPOSED = {
  times: [0, 1, 2],
  model: { name: 'm', bodies: [{ name: 'a', geometry: [] }, { name: 'b', geometry: [] }] },
  seams: [{ time: 0.5, label: 'clip A | transition' }, { time: 1.5, label: 'transition | clip B' }],
  ghosts: [
    { name: 'fade', label: 'cross-fade', coordinates: { q: [0, 1, 2] }, forces: { tau: [1, 1, 1], 'contact:foot:normal': [5, 5, 5] }, bodies: { a: { position: [[0, 0, 0], [0, 1, 0], [0, 2, 0]], quaternion: [] } } },
    { name: 'hermite', label: '', coordinates: { q: [0, 0.5, 2] }, forces: {}, bodies: { b: { position: [[0, 0, 0], [1, 0, 0], [2, 0, 0]], quaternion: [] } } },
  ],
};

test('seams become labelled timeline marks', () => {
  const marks = seamMarks(COMPOSED.seams);
  assert.deepEqual(marks.map((m) => [m.time, m.label, m.kind]), [[0.5, 'clip A | transition', 'seam'], [1.5, 'transition | clip B', 'seam']]);
  assert.match(marks[0].title, /t = 0\.500 s/);
  assert.deepEqual(seamMarks(undefined), []);
});

test('ghost series follow their toggles and split like the motion\'s own', () => {
  const all = ghostSeries(COMPOSED);
  assert.deepEqual(all.coordinates.map((g) => [g.of, g.label, g.rank]), [['q', 'q (cross-fade)', 0], ['q', 'q (hermite)', 1]]);
  assert.deepEqual(all.forces.map((g) => g.of), ['tau']);
  assert.deepEqual(all.contacts.map((g) => g.of), ['contact:foot:normal']);
  const one = ghostSeries(COMPOSED, { fade: false });
  assert.deepEqual(one.coordinates.map((g) => g.label), ['q (hermite)']);
  assert.equal(ghostShown({}, 'x'), true);
  assert.equal(ghostShown({ x: false }, 'x'), false);
});

test('a ghost plays as a motion of the bodies it poses, on the motion\'s times, without forces', () => {
  const g = ghostMotion(COMPOSED, COMPOSED.ghosts[0]);
  assert.equal(g.times, COMPOSED.times);
  assert.deepEqual(g.model.bodies.map((b) => b.name), ['a']);
  assert.deepEqual(Object.keys(g.bodies), ['a']);
  assert.deepEqual(g.forces, {});
  assert.equal(g.kind, 'ghost:fade');
});

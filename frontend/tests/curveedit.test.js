// The curve editor's logic: the series a schema declares (x-series), and the spec a moved, added or
// deleted point makes, through the command stack (one command, undone exactly).
// The schemas are shaped as pydantic writes them ($ref, anyOf with null, a discriminated oneOf);
// tests/browser/test_frontend_logic.py runs the same module on the server's real schemas.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { addEdit, declaredSeries, deleteEdit, interpolate, moveEdit, seriesPoints, timeBounds, MIN_GAP } from '../src/curveedit.js';
import { createCommandStack, setSpecFields } from '../src/commands.js';

const SAMPLES = { type: 'object', properties: { times: { type: 'array', items: { type: 'number' } }, values: { type: 'object', additionalProperties: { type: 'array', items: { type: 'number' } } } } };
const SIMULATE = {
  type: 'object', $defs: { Samples: SAMPLES },
  properties: {
    kind: { const: 'simulate' },
    controls: { anyOf: [{ $ref: '#/$defs/Samples' }, { type: 'null' }], default: null, 'x-series': { layout: 'samples', motion: 'forces', min_samples: 1 } },
    // a Samples field without the declaration is not a curve to edit
    other: { anyOf: [{ $ref: '#/$defs/Samples' }, { type: 'null' }] },
  },
};
const COLUMN = { type: 'object', additionalProperties: { type: 'array', items: { type: 'number' } } };
const HYBRID = {
  type: 'object',
  properties: {
    times: { type: 'array', items: { type: 'number' } },
    motion: { ...COLUMN, 'x-series': { layout: 'columns', times: 'times', motion: 'coordinates', min_samples: 2 } },
    force: { ...COLUMN, 'x-series': { layout: 'columns', times: 'times', motion: 'forces', min_samples: 2 } },
  },
};
const TRACKING = {
  type: 'object',
  $defs: {
    Keyframe: { type: 'object', properties: { time: { type: 'number' }, value: { type: 'array', items: { type: 'number' } } } },
    KeyframedPath: { type: 'object', properties: { keyframes: { type: 'array', items: { $ref: '#/$defs/Keyframe' } }, interpolation: { enum: ['linear', 'cubic'] } } },
    Figure: { type: 'object', properties: { type: { const: 'figure' }, name: { type: 'string' }, joints: { anyOf: [{ type: 'object', additionalProperties: { $ref: '#/$defs/KeyframedPath' } }, { type: 'null' }], 'x-series': { layout: 'keyframes', motion: 'coordinates', qualified_by: 'name', min_samples: 1 } } } },
    Particle: { type: 'object', properties: { type: { const: 'particle' }, name: { type: 'string' }, target: { $ref: '#/$defs/KeyframedPath' } } },
  },
  properties: { objects: { type: 'array', items: { oneOf: [{ $ref: '#/$defs/Particle' }, { $ref: '#/$defs/Figure' }], discriminator: { propertyName: 'type', mapping: {} } } } },
};

const simulate = { kind: 'simulate', controls: { times: [0, 0.5, 1], values: { a: [0, 2, 0], b: [1, 1, 3] } }, other: { times: [0], values: { c: [1] } } };
const hybrid = { times: [0, 1, 2], motion: { shoulder: [0, 0.5, 0] }, force: { elbow: [0, 1, 2] } };
const tracking = {
  objects: [
    { type: 'particle', name: 'p', target: { keyframes: [{ time: 0, value: [0, 0, 0] }] } },
    { type: 'figure', name: 'arm', joints: { shoulder: { keyframes: [{ time: 0, value: [0] }, { time: 1, value: [1.2] }], interpolation: 'cubic' }, ball: { keyframes: [{ time: 0, value: [1, 2] }, { time: 2, value: [3, 4] }] } } },
  ],
};

function apply(spec, edit) {
  let s = spec;
  const stack = createCommandStack();
  stack.execute(setSpecFields({ get: () => s, set: (next) => { s = next; } }, edit.values, edit.label));
  const after = s;
  stack.undo();
  assert.deepEqual(s, spec); // one command, undone exactly
  return after;
}

test('the series a schema declares, found from the schema and the spec, not from field names', () => {
  const sim = declaredSeries(SIMULATE, simulate);
  assert.deepEqual(sim.map((s) => [s.label, s.field, s.timesPath, s.motion.group, s.motion.name]),
    [['controls: a', 'controls', 'controls.times', 'forces', 'a'], ['controls: b', 'controls', 'controls.times', 'forces', 'b']]);
  assert.deepEqual(declaredSeries(SIMULATE, { ...simulate, controls: null }), []);
  const hyb = declaredSeries(HYBRID, hybrid);
  assert.deepEqual(hyb.map((s) => [s.label, s.timesPath, s.min, s.motion.group]), [['motion: shoulder', 'times', 2, 'coordinates'], ['force: elbow', 'times', 2, 'forces']]);
  // a column whose length is not that of the times is not offered (the server would refuse it anyway)
  assert.deepEqual(declaredSeries(HYBRID, { ...hybrid, force: { elbow: [1] } }).map((s) => s.name), ['shoulder']);
  const tr = declaredSeries(TRACKING, tracking);
  assert.deepEqual(tr.map((s) => [s.label, s.field, s.component, s.motion.name]),
    [['joints: arm.shoulder', 'objects.1.joints', 0, 'arm.shoulder'], ['joints: arm.ball[0]', 'objects.1.joints', 0, null], ['joints: arm.ball[1]', 'objects.1.joints', 1, null]]);
  assert.deepEqual(seriesPoints(tracking, tr[2]), [{ time: 0, value: 2 }, { time: 2, value: 4 }]);
  assert.deepEqual(seriesPoints(hybrid, hyb[1]), [{ time: 0, value: 0 }, { time: 1, value: 1 }, { time: 2, value: 2 }]);
});

test('a moved point keeps between its neighbours; shared times move for every series on them', () => {
  const [a, b] = declaredSeries(SIMULATE, simulate);
  const edit = moveEdit(simulate, a, 1, { time: 0.61234567, value: 3.123456 });
  const after = apply(simulate, edit);
  assert.deepEqual(after.controls, { times: [0, 0.6123, 1], values: { a: [0, 3.1235, 0], b: [1, 1, 3] } });
  assert.equal(after.other, simulate.other);
  assert.match(edit.label, /move controls: a point 2/);
  // dragged past the next point: held just before it
  assert.equal(apply(simulate, moveEdit(simulate, b, 1, { time: 5, value: 1 })).controls.times[1], 1 - MIN_GAP);
  assert.deepEqual(timeBounds(seriesPoints(simulate, a), 0), [0, 0.5 - MIN_GAP]);
  const [shoulder, elbow] = declaredSeries(HYBRID, hybrid);
  const h = apply(hybrid, moveEdit(hybrid, elbow, 2, { time: 2.5, value: -1 }));
  assert.deepEqual(h, { times: [0, 1, 2.5], motion: { shoulder: [0, 0.5, 0] }, force: { elbow: [0, 1, -1] } });
  assert.equal(moveEdit(hybrid, shoulder, 3, { time: 1, value: 1 }), null);
  const [sh, , ball1] = declaredSeries(TRACKING, tracking);
  const t = apply(tracking, moveEdit(tracking, sh, 1, { time: 1.5, value: -0.4 }));
  assert.deepEqual(t.objects[1].joints.shoulder, { keyframes: [{ time: 0, value: [0] }, { time: 1.5, value: [-0.4] }], interpolation: 'cubic' });
  assert.equal(t.objects[1].joints.ball, tracking.objects[1].joints.ball);
  assert.equal(t.objects[0], tracking.objects[0]);
  const t2 = apply(tracking, moveEdit(tracking, ball1, 0, { time: 0.2, value: 9 }));
  assert.deepEqual(t2.objects[1].joints.ball.keyframes[0], { time: 0.2, value: [1, 9] });
});

test('an added point goes in time order; the series sharing its times get their own value there', () => {
  const [a] = declaredSeries(SIMULATE, simulate);
  const edit = addEdit(simulate, a, { time: 0.75, value: 5 });
  assert.equal(edit.index, 2);
  assert.deepEqual(apply(simulate, edit).controls, { times: [0, 0.5, 0.75, 1], values: { a: [0, 2, 5, 0], b: [1, 1, 2, 3] } });
  assert.equal(addEdit(simulate, a, { time: 0.5004, value: 1 }), null); // on an existing point's time
  assert.deepEqual(apply(simulate, addEdit(simulate, a, { time: 3, value: 1 })).controls.times, [0, 0.5, 1, 3]);
  const all = declaredSeries(HYBRID, hybrid);
  const h = apply(hybrid, addEdit(hybrid, all[0], { time: 0.5, value: 2 }, all));
  assert.deepEqual(h, { times: [0, 0.5, 1, 2], motion: { shoulder: [0, 2, 0.5, 0] }, force: { elbow: [0, 0.5, 1, 2] } });
  const tr = declaredSeries(TRACKING, tracking);
  const t = apply(tracking, addEdit(tracking, tr[2], { time: 1, value: 7 }, tr));
  assert.deepEqual(t.objects[1].joints.ball.keyframes, [{ time: 0, value: [1, 2] }, { time: 1, value: [2, 7] }, { time: 2, value: [3, 4] }]);
  assert.equal(t.objects[1].joints.shoulder, tracking.objects[1].joints.shoulder);
  assert.equal(interpolate([0, 1], [0, 10], -1), 0);
  assert.equal(interpolate([0, 1], [0, 10], 0.25), 2.5);
});

test('a deleted point goes from every series on its times, never below what the server takes', () => {
  const [a] = declaredSeries(SIMULATE, simulate);
  const edit = deleteEdit(simulate, a, 1);
  assert.deepEqual(apply(simulate, edit).controls, { times: [0, 1], values: { a: [0, 0], b: [1, 3] } });
  const one = { ...simulate, controls: { times: [0], values: { a: [1] } } };
  assert.equal(deleteEdit(one, declaredSeries(SIMULATE, one)[0], 0), null); // min_samples 1
  const all = declaredSeries(HYBRID, hybrid);
  assert.deepEqual(apply(hybrid, deleteEdit(hybrid, all[1], 0, all)), { times: [1, 2], motion: { shoulder: [0.5, 0] }, force: { elbow: [1, 2] } });
  const two = { times: [0, 1], motion: { shoulder: [0, 1] }, force: {} };
  assert.equal(deleteEdit(two, declaredSeries(HYBRID, two)[0], 0), null); // min_samples 2
  const tr = declaredSeries(TRACKING, tracking);
  const t = apply(tracking, deleteEdit(tracking, tr[0], 1, tr));
  assert.deepEqual(t.objects[1].joints.shoulder.keyframes, [{ time: 0, value: [0] }]);
  assert.equal(deleteEdit(t, declaredSeries(TRACKING, t)[0], 0), null);
});

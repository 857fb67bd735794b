// The pure parts of the panels: progress events -> chart columns, job run times, plot series.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { logRange, progressColumns } from '../src/progresschart.js';
import { objectiveText, runTime } from '../src/history.js';
import { resampled, splitSeries } from '../src/plots.js';

test('progress events become columns by iteration; a replayed event keeps the latest; 0 is not on the log axis', () => {
  const cols = progressColumns([
    { iteration: 0, objective: 10, constraint_violation: 1 },
    { iteration: 2, objective: 4, constraint_violation: 0 },
    { iteration: 1, objective: 6, constraint_violation: 0.1 },
    { iteration: 2, objective: 3, constraint_violation: 1e-9 },
    { objective: 1 },
  ]);
  assert.deepEqual(cols, [[0, 1, 2], [10, 6, 3], [1, 0.1, 1e-9]]);
  assert.deepEqual(progressColumns([{ iteration: 0, objective: null, constraint_violation: 0 }]), [[0], [null], [null]]);
});

test('a job ran from started_at to finished_at (or until now while it runs)', () => {
  assert.equal(runTime({ started_at: null }), null);
  assert.equal(runTime({ started_at: '2026-01-01T00:00:00Z', finished_at: '2026-01-01T00:00:01.250Z' }), 1.25);
  assert.equal(runTime({ started_at: '2026-01-01T00:00:00Z' }, Date.parse('2026-01-01T00:00:03Z')), 3);
  assert.equal(objectiveText(941.4242), '941.4');
  assert.equal(objectiveText(null), '–');
  assert.equal(objectiveText(1.5e-7), '1.50e-7');
});

test('series split into applied forces, contact forces and coordinates; another motion is read on these times', () => {
  const m = { times: [0, 1, 2], forces: { knee: [1, 2, 3], 'contact:toe:normal': [0, 5, 0] }, coordinates: { x: [0, 1, 2] } };
  const s = splitSeries(m);
  assert.deepEqual(Object.keys(s.forces), ['knee']);
  assert.deepEqual(Object.keys(s.contacts), ['contact:toe:normal']);
  assert.deepEqual(s.coordinates, m.coordinates);
  const other = { times: [0, 2], forces: { knee: [0, 4] } };
  assert.deepEqual(resampled(m.times, other, { knee: other.forces.knee, missing: undefined }), { knee: [0, 2, 4] });
});

test("the violation axis spans whole decades and is never empty, zero or denormal", () => {
  assert.deepEqual(logRange(3e-7, 0.2), [1e-7, 1]);
  assert.deepEqual(logRange(null, null), [1e-12, 1]); // every violation 0 (not drawn): still a range
  assert.deepEqual(logRange(1e-320, 1e-320), [1e-16, 1e-15]); // a denormal is floored
  assert.deepEqual(logRange(0.5, 0.5), [0.1, 1]);
});

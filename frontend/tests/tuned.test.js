// A tune job's result, read for the Results tab: the tuned numbers and the spec to run them again.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { tunedOf, tunedText } from '../src/tuned.js';

test('a task tuning gives its numbers and the tuned spec of its kind', () => {
  const spec = { kind: 'tracking', objects: [{ name: 'arm', gains: { kp: 900, kd: 60 } }] };
  const motion = { kind: 'tune', solver_state: { tuned: { 'arm.kp': 900, 'arm.kd': 60 }, tracking: spec, search: { method: 'cma' } } };
  const tuned = tunedOf(motion);
  assert.deepEqual(tuned.numbers, { 'arm.kp': 900, 'arm.kd': 60 });
  assert.equal(tuned.spec, spec);
  assert.deepEqual(JSON.parse(tunedText(tuned)), spec);
});

test("a creature's tuned gait is its numbers, copied as the controller; other results have none", () => {
  const gait = { type: 'oscillator', amplitude: [0.3, 0.4], frequency: 1.2, servo: { kp: 1 } };
  const tuned = tunedOf({ kind: 'tune', solver_state: { controller: gait } });
  assert.deepEqual(tuned.numbers, { amplitude: [0.3, 0.4], frequency: 1.2 });
  assert.equal(tuned.spec, null);
  assert.deepEqual(JSON.parse(tunedText(tuned)), gait);
  assert.equal(tunedOf({ kind: 'particle', solver_state: { primal: [1, 2] } }), null);
  assert.equal(tunedOf({ kind: 'control_graph', solver_state: { parameters: { a: 1 } } }), null);
  assert.equal(tunedOf(null), null);
});

// A solver's iterate posed at a time (iterates.js): linear between its samples, held at its ends.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { iterateAt } from '../src/iterates.js';

const iterate = { iteration: 4, times: [0, 0.5, 1.5], coordinates: { x: [0, 1, 3], y: [2, 2, 0] } };

test('an iterate between its samples is linear in time', () => {
  assert.deepEqual(iterateAt(iterate, 0.25), { x: 0.5, y: 2 });
  assert.deepEqual(iterateAt(iterate, 1.0), { x: 2, y: 1 });
  assert.deepEqual(iterateAt(iterate, 0.5), { x: 1, y: 2 });
});

test('an iterate is held at its ends, and an empty one gives nothing', () => {
  assert.deepEqual(iterateAt(iterate, -1), { x: 0, y: 2 });
  assert.deepEqual(iterateAt(iterate, 9), { x: 3, y: 0 });
  assert.deepEqual(iterateAt({ times: [], coordinates: {} }, 0), {});
});

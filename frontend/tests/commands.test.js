// Spec paths and the command stack: an edit and its undo leave the spec exactly as it was.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { getPath, setPath } from '../src/specpath.js';
import { createCommandStack, replaceSpec, setSpecFields } from '../src/commands.js';

test('getPath and setPath address nested fields without mutating the input', () => {
  const spec = { kind: 'jump', target: { x: 1, y: 0 }, phases: [{ duration: 0.4 }] };
  assert.equal(getPath(spec, 'target.x'), 1);
  assert.equal(getPath(spec, 'phases.0.duration'), 0.4);
  assert.equal(getPath(spec, 'target.z'), undefined);
  assert.equal(getPath(spec, 'nothing.here'), undefined);
  const next = setPath(spec, 'target.x', 2);
  assert.equal(next.target.x, 2);
  assert.equal(spec.target.x, 1);
  assert.equal(next.phases, spec.phases); // untouched branches are shared
  const arr = setPath(spec, 'phases.0.duration', 0.5);
  assert.ok(Array.isArray(arr.phases));
  assert.equal(arr.phases[0].duration, 0.5);
  assert.deepEqual(setPath({}, 'a.b', 3), { a: { b: 3 } });
  assert.throws(() => getPath(spec, ''), /bad spec path/);
});

function storeOf(spec) {
  const log = [];
  return {
    log,
    get: () => spec,
    set: (s, reason) => { spec = s; log.push(reason); },
  };
}

test('a handle edit sets its fields, undo restores them, redo sets them again', () => {
  const store = storeOf({ kind: 'particle', start: 0, end: 1 });
  const stack = createCommandStack();
  stack.execute(setSpecFields(store, { end: 1.4 }, 'move end'));
  assert.equal(store.get().end, 1.4);
  assert.ok(stack.canUndo);
  stack.undo();
  assert.deepEqual(store.get(), { kind: 'particle', start: 0, end: 1 });
  assert.ok(stack.canRedo);
  stack.redo();
  assert.equal(store.get().end, 1.4);
  assert.deepEqual(store.log, ['move end', 'undo move end', 'move end']);
  assert.deepEqual(stack.toJSON().done, [{ type: 'SetSpecFields', label: 'move end', before: { end: 1 }, after: { end: 1.4 } }]);
});

test('a new command clears redo; replacing the spec is undoable', () => {
  const store = storeOf({ kind: 'particle', end: 1 });
  const stack = createCommandStack();
  stack.execute(setSpecFields(store, { end: 2 }));
  stack.undo();
  stack.execute(replaceSpec(store, { kind: 'particle', end: 3, mass: 2 }));
  assert.ok(!stack.canRedo);
  stack.undo();
  assert.deepEqual(store.get(), { kind: 'particle', end: 1 });
  assert.equal(stack.undo(), null);
});

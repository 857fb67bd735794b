// Every edit is a command with execute/undo and a JSON form, kept on one stack, so Ctrl+Z
// works the same for a dragged handle and for text typed into the spec editor.

import { getPath, setPath } from './specpath.js';

export function createCommandStack({ limit = 100 } = {}) {
  const done = [];
  const undone = [];
  return {
    execute(cmd) {
      cmd.execute();
      done.push(cmd);
      if (done.length > limit) done.shift();
      undone.length = 0;
    },
    undo() {
      const cmd = done.pop();
      if (!cmd) return null;
      cmd.undo();
      undone.push(cmd);
      return cmd;
    },
    redo() {
      const cmd = undone.pop();
      if (!cmd) return null;
      cmd.execute();
      done.push(cmd);
      return cmd;
    },
    get canUndo() { return done.length > 0; },
    get canRedo() { return undone.length > 0; },
    toJSON() { return { done: done.map((c) => c.toJSON()), undone: undone.map((c) => c.toJSON()) }; },
  };
}

// Sets some spec fields (e.g. {"end": 1.4} from a dragged handle). `store` holds the current
// spec: {get() -> spec, set(spec, reason)}. The before values are read when the command is
// built, i.e. from the spec the drag started on.
export function setSpecFields(store, values, label = 'edit') {
  const before = {};
  for (const path of Object.keys(values)) before[path] = getPath(store.get(), path);
  const apply = (vals, reason) => {
    let spec = store.get();
    for (const [path, v] of Object.entries(vals)) spec = setPath(spec, path, v);
    store.set(spec, reason);
  };
  return {
    label,
    execute: () => apply(values, label),
    undo: () => apply(before, `undo ${label}`),
    toJSON: () => ({ type: 'SetSpecFields', label, before, after: values }),
  };
}

// Replaces the whole spec (text typed into the editor, a job loaded from the history).
export function replaceSpec(store, spec, label = 'edit spec') {
  const before = store.get();
  return {
    label,
    execute: () => store.set(spec, label),
    undo: () => store.set(before, `undo ${label}`),
    toJSON: () => ({ type: 'ReplaceSpec', label, before, after: spec }),
  };
}

// What a tune job found, read off its Motion's solver_state: the tuned numbers by name, and the spec to
// run them again (a control_graph or tracking spec with them in place), or the tuned gait of a
// creature (no spec of its own: it goes into a tune or locomotion spec's `controller`). Pure.

export function tunedOf(motion) {
  const state = motion?.solver_state;
  if (!state || typeof state !== 'object') return null;
  const spec = Object.values(state).find((v) => v && typeof v === 'object' && !Array.isArray(v) && typeof v.kind === 'string') ?? null;
  if (state.tuned && typeof state.tuned === 'object') return { numbers: { ...state.tuned }, spec, controller: null };
  const gait = state.controller;
  if (motion.kind === 'tune' && gait && typeof gait === 'object') {
    const numbers = Object.fromEntries(Object.entries(gait).filter(([, v]) => typeof v === 'number' || Array.isArray(v)));
    return { numbers, spec, controller: gait };
  }
  return null;
}

// The text a person copies: the spec to run again, else the tuned controller.
export function tunedText(tuned) {
  return JSON.stringify(tuned.spec ?? tuned.controller ?? tuned.numbers, null, 2);
}

// Pure: which finished job already holds the answer to a spec, so that undo, redo, picking a
// kind again or releasing Hold reopen that job instead of solving the same spec twice. A spec's
// key leaves out what does not change its answer's meaning: `warm_start` (where the solver
// started) and `window` (the page keeps a window as the timeline's selection; windowed solves
// are not recorded, since they hold the rest of an earlier motion).

const IGNORED = new Set(['warm_start', 'window']);

// JSON with object keys sorted at every level, so two equal specs give one key.
function stable(v) {
  if (Array.isArray(v)) return `[${v.map(stable).join(',')}]`;
  if (v && typeof v === 'object') {
    return `{${Object.keys(v).sort().filter((k) => v[k] !== undefined).map((k) => `${JSON.stringify(k)}:${stable(v[k])}`).join(',')}}`;
  }
  return JSON.stringify(v ?? null);
}

export function specKey(spec) {
  if (!spec || typeof spec !== 'object') return stable(spec);
  return stable(Object.fromEntries(Object.entries(spec).filter(([k]) => !IGNORED.has(k))));
}

// spec key -> job id, newest answer wins; bounded so a long session does not grow without end.
export function createSpecAnswers({ limit = 200 } = {}) {
  const byKey = new Map();
  return {
    record(spec, jobId) {
      const key = specKey(spec);
      byKey.delete(key);
      byKey.set(key, jobId);
      if (byKey.size > limit) byKey.delete(byKey.keys().next().value);
    },
    lookup: (spec) => byKey.get(specKey(spec)) ?? null,
    forget(jobId) { for (const [k, id] of byKey) if (id === jobId) byKey.delete(k); },
    get size() { return byKey.size; },
  };
}

// The newest job of a kind that has a motion to show, from a jobs list (newest first), or null.
export function latestResultOf(jobs, kind) {
  return (jobs ?? []).find((j) => j.kind === kind && (j.status === 'succeeded' || j.status === 'infeasible') && j.spec) ?? null;
}

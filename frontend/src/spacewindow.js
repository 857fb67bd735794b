// Spacetime windows (Cohen 1992): re-solving only the part of a spacetime result between t0 and
// t1, the rest held at the earlier job's values. The window is the page's selection, never a
// field the spec keeps: a solve carries it only while it is selected. Pure.

import { hasField } from './schemaform.js';

// The transcriptions the server re-solves windows of (with ipopt).
export const WINDOW_TRANSCRIPTIONS = ['hermite_simpson', 'bspline'];
export const MIN_SPAN = 0.01; // s: a drag shorter than this is a click, not a window

const fieldDefault = (schema, name) => schema?.properties?.[name]?.default;

// Whether a window of `motion` (the result of job `jobId`) can be re-solved with `spec`:
// both spacetime, the spec's schema has `window`, a transcription and solver that take windows.
export function windowable({ spec, schema, motion, jobId }) {
  if (!spec || !motion || !jobId) return false;
  if (spec.kind !== 'spacetime' || motion.kind !== 'spacetime' || !hasField(schema, 'window')) return false;
  const transcription = spec.transcription ?? fieldDefault(schema, 'transcription') ?? 'hermite_simpson';
  const solver = spec.solver ?? fieldDefault(schema, 'solver') ?? 'ipopt';
  return WINDOW_TRANSCRIPTIONS.includes(transcription) && solver === 'ipopt';
}

// Two times (either order) -> {t0, t1} inside range, rounded to ms; null if shorter than MIN_SPAN.
export function clampWindow(a, b, range) {
  const lo = Math.max(Math.min(a, b), range.start);
  const hi = Math.min(Math.max(a, b), range.end);
  const t0 = Number(lo.toFixed(3));
  const t1 = Number(hi.toFixed(3));
  return t1 - t0 >= MIN_SPAN ? { t0, t1 } : null;
}

export function withoutWindow(spec) {
  if (!spec || !('window' in spec)) return spec;
  const { window: _, ...rest } = spec;
  return rest;
}

// The spec a window re-solve submits: the window, and the job whose result it re-solves.
export function windowedSpec(spec, window, jobId) {
  return { ...withoutWindow(spec), window: { t0: window.t0, t1: window.t1 }, warm_start: jobId };
}

export const windowText = (w) => `${w.t0.toFixed(3)}–${w.t1.toFixed(3)} s`;

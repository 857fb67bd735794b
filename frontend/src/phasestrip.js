// The phases of a spec (phases.js) as a strip under the timeline's scrubber, on the same time
// axis: one segment per phase, and a handle at the end of each that a person drags to change
// that phase's duration (the later phases move with it). One command per drag, on release.

import { clampDuration, phaseSpans } from './phases.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const PALETTE = ['#3b5b7e', '#6b4e2e', '#3e6b4b', '#6b3e5e', '#5e5b2e'];

export function createPhaseStrip(el, { onCommit }) {
  el.classList.add('phase-strip');
  el.hidden = true;
  let phases = null;
  let span = 1;    // seconds across the strip
  let drag = null;

  function draw(preview = null) {
    if (!phases) { el.hidden = true; el.innerHTML = ''; return; }
    el.hidden = false;
    const entries = phases.entries.map((e, i) => (preview && preview.index === i ? { ...e, value: preview.value } : e));
    const spans = phaseSpans(entries, span);
    const pct = (t) => `${(100 * t) / span}%`;
    el.innerHTML = spans.map((s, i) => `
      <div class="phase${s.free ? ' free' : ''}" data-index="${i}" style="left:${pct(s.start)};width:${pct(s.duration)};background:${PALETTE[i % PALETTE.length]}"
           title="${esc(entries[i].path)} = ${s.free ? 'free (the solver chooses)' : `${s.duration.toFixed(3)} s`}">
        <span class="phase-label">${esc(entries[i].label)} ${s.free ? 'free' : `${s.duration.toFixed(2)} s`}</span></div>
      <div class="phase-boundary" data-index="${i}" style="left:${pct(s.end)}" role="slider" tabindex="0"
           aria-label="end of ${esc(entries[i].label)} (duration ${s.duration.toFixed(3)} s)" aria-valuenow="${s.duration.toFixed(3)}"></div>`).join('');
  }

  function durationAt(e) {
    const rect = el.getBoundingClientRect();
    const t = ((e.clientX - rect.left) / rect.width) * drag.span;
    return clampDuration(phases.entries[drag.index], t - drag.phaseStart);
  }

  el.addEventListener('pointerdown', (e) => {
    const b = e.target.closest('.phase-boundary');
    if (!b || !phases) return;
    e.preventDefault();
    const index = Number(b.dataset.index);
    const spans = phaseSpans(phases.entries, span);
    drag = { index, span, phaseStart: spans[index].start, value: spans[index].duration, pointer: e.pointerId };
    el.setPointerCapture(e.pointerId);
    el.classList.add('dragging');
  });
  el.addEventListener('pointermove', (e) => {
    if (!drag) return;
    drag.value = durationAt(e);
    draw({ index: drag.index, value: drag.value });
  });
  const finish = (commit) => {
    if (!drag) return;
    const d = drag;
    drag = null;
    el.classList.remove('dragging');
    const entry = phases.entries[d.index];
    if (commit && d.value !== entry.value) onCommit({ [entry.path]: d.value }, `${entry.label} duration`);
    else draw();
  };
  el.addEventListener('pointerup', () => finish(true));
  el.addEventListener('pointercancel', () => finish(false));
  // Keys on a focused boundary: arrows move it by 10 ms, one command each.
  el.addEventListener('keydown', (e) => {
    const b = e.target.closest('.phase-boundary');
    if (!b || !phases || !['ArrowLeft', 'ArrowRight'].includes(e.key)) return;
    e.preventDefault();
    const entry = phases.entries[Number(b.dataset.index)];
    const now = entry.value ?? phaseSpans(phases.entries, span)[Number(b.dataset.index)].duration;
    onCommit({ [entry.path]: clampDuration(entry, now + (e.key === 'ArrowRight' ? 0.01 : -0.01)) }, `${entry.label} duration`);
  });

  return {
    // phases: findPhases(...) or null; range: the motion's {start, end} (s)
    set(p, range) {
      phases = p;
      const total = p ? phaseSpans(p.entries, 0).reduce((s, x) => Math.max(s, x.end), 0) : 0;
      span = Math.max((range?.end ?? 0) - (range?.start ?? 0), total, 1e-3);
      if (!drag) draw();
    },
    get phases() { return phases; },
    get dragging() { return drag !== null; },
  };
}

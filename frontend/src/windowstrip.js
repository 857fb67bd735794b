// The spacetime window on the timeline: a track under the scrubber (same time axis) where a drag
// selects [t0, t1], the band of the selection, and a line with its times, "Re-solve window" and
// "Clear". Shown only while the current motion and spec can re-solve a window (spacewindow.js).
// The selection itself is the session's: this strip shows it and reports drags and presses.

import { clampWindow, windowText } from './spacewindow.js';

export function createWindowStrip(track, tools, { onSelect, onSolve, onClear }) {
  track.classList.add('window-track');
  track.title = 'drag to select a window of the motion to re-solve (or shift+drag on a plot)';
  tools.innerHTML = `
    <span class="window-readout muted">drag on the window track (or shift+drag on a plot) to select a spacetime window</span>
    <button data-act="window-solve" disabled title="re-solve only the selected window of the current motion">Re-solve window</button>
    <button data-act="window-clear" disabled title="forget the window: later solves solve the whole motion">Clear window</button>`;
  const readout = tools.querySelector('.window-readout');
  const solveBtn = tools.querySelector('[data-act=window-solve]');
  const clearBtn = tools.querySelector('[data-act=window-clear]');
  let enabled = false;
  let selection = null;
  let range = { start: 0, end: 0 };
  let drag = null; // {from, preview}

  const pct = (t) => `${(100 * (t - range.start)) / Math.max(range.end - range.start, 1e-9)}%`;
  const timeAt = (e) => {
    const r = track.getBoundingClientRect();
    return range.start + ((e.clientX - r.left) / Math.max(r.width, 1)) * (range.end - range.start);
  };

  function draw() {
    track.hidden = !enabled;
    tools.hidden = !enabled;
    const shown = drag?.preview ?? selection;
    track.innerHTML = shown
      ? `<div class="window-sel${drag ? ' preview' : ''}" style="left:${pct(shown.t0)};width:calc(${pct(shown.t1)} - ${pct(shown.t0)})"></div>`
      : '<span class="window-empty">window</span>';
    readout.textContent = selection
      ? `window ${windowText(selection)}: every edit re-solves only this window (Solve solves all of it)`
      : 'drag on the window track (or shift+drag on a plot) to select a spacetime window';
    solveBtn.disabled = !selection;
    clearBtn.disabled = !selection;
  }

  track.addEventListener('pointerdown', (e) => {
    if (!enabled || e.button !== 0) return;
    e.preventDefault();
    drag = { from: timeAt(e), preview: null };
    track.setPointerCapture(e.pointerId);
  });
  track.addEventListener('pointermove', (e) => {
    if (!drag) return;
    drag.preview = clampWindow(drag.from, timeAt(e), range);
    draw();
  });
  track.addEventListener('pointerup', (e) => {
    if (!drag) return;
    const w = clampWindow(drag.from, timeAt(e), range);
    drag = null;
    draw();
    if (w) onSelect(w);
  });
  track.addEventListener('pointercancel', () => { drag = null; draw(); });
  solveBtn.addEventListener('click', () => onSolve());
  clearBtn.addEventListener('click', () => onClear());
  draw();

  return {
    // state: {enabled, window, range}
    set(state) { enabled = state.enabled; selection = state.window; range = state.range ?? range; if (!drag) draw(); },
    get window() { return selection; },
  };
}

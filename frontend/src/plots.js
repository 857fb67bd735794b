// uPlot charts of every series the Motion carries: joint torques and other applied forces (what
// the optimizer chose), contact forces (series named "contact:..."), and coordinates (what they
// did). The chart cursor is the timeline's playhead; pressing or dragging on a chart scrubs the
// timeline, shift+dragging selects a spacetime window. A compared motion's series are drawn
// dashed beside the current ones, a composed motion's ghosts dotted; seams, the window and the
// control points of a control-point solution are drawn over the curves (plotmarks.js).
// The curve editor (first, shown when the spec's schema declares series over time, curveedit.js):
// a picked series' points, dragged, added and deleted, over what the motion did with it.

import uPlot from 'uplot';
import { isContactSeries } from './contacts.js';
import { sampleSeries } from './playback.js';
import { createPlotMarks } from './plotmarks.js';
import { controlPointCoordinates, controlPoints, valueExtent } from './controlpoints.js';
import { ghostSeries } from './composed.js';
import { violationMarks } from './checks.js';
import { clampWindow } from './spacewindow.js';
import { addEdit, declaredSeries, deleteEdit, moveEdit, pointsExtent, seriesPoints } from './curveedit.js';

const PALETTE = ['#ffb454', '#6cb6ff', '#5fd38d', '#f47c7c', '#c79bff', '#4dd4d4', '#e6d36a', '#ff8ad8'];
const AXIS = { stroke: '#9aa4b2', grid: { stroke: '#262b33', width: 1 }, ticks: { stroke: '#323844', width: 1 } };
const SHOWN = 8; // series drawn at first; the legend turns the others on

const fmt = (v) => (v == null ? '–' : v.toPrecision(4));
const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

// The playhead is a line of our own, moved by a transform every frame (the compositor alone
// redraws it); the legend's values follow at most LEGEND_HZ while playing, since each update
// lays out and paints every row of the legend.
const LEGEND_HZ = 10;

const GHOST_DASHES = [[2, 3], [8, 3, 2, 3], [1, 5]];
const withAlpha = (hex, a) => `${hex}${Math.round(a * 255).toString(16).padStart(2, '0')}`;

// onWindow(window): a shift+drag selected [t0, t1]; canWindow(): whether windows are offered.
function createChart(el, title, { onSeek, onWindow = () => {}, canWindow = () => false, onKeyframe, onCurve }) {
  el.innerHTML = `<div class="plot-title"><span>${title}</span><span class="plot-tools"></span></div><div class="plot-body"></div>`;
  const body = el.querySelector('.plot-body');
  el.classList.add('empty');
  let chart = null;
  let playhead = null;
  let hovering = false;
  let pressed = false;
  let time = 0;
  let names = [];
  let legendAt = -Infinity;
  let selecting = null; // {from} while shift+dragging a window
  const marks = createPlotMarks({ onKeyframe, onCurve });

  const size = () => ({ width: Math.max(body.clientWidth, 100), height: Math.max(el.clientHeight - 58, 80) });

  function showTime(t, playing = false) {
    time = t;
    if (!chart) return;
    playhead.style.transform = `translateX(${chart.valToPos(t, 'x')}px)`;
    const now = performance.now();
    if (hovering || (playing && now - legendAt < 1000 / LEGEND_HZ)) return;
    legendAt = now;
    chart.setCursor({ left: chart.valToPos(t, 'x'), top: chart.over.clientHeight / 2 });
  }

  const timeAt = (e) => chart.posToVal(e.clientX - chart.over.getBoundingClientRect().left, 'x');
  const seekAt = (e) => onSeek(timeAt(e));
  const span = () => ({ start: chart.scales.x.min, end: chart.scales.x.max });

  // series: {name: values}; other: {name: values} of the compared motion on the same times;
  // ghosts: [{of, label, values, rank}] on the same times; extent / xExtent: [lo, hi] the y / x axis must hold.
  function setSeries(times, series, other = {}, ghosts = [], extent = null, xExtent = null) {
    marks.detach();
    chart?.destroy();
    chart = null;
    names = Object.keys(series);
    el.classList.toggle('empty', names.length === 0);
    if (names.length === 0) return;
    // A series one shorter than times (forces on intervals) is padded so uPlot accepts it.
    const column = (v) => times.map((_, i) => (i < v.length ? v[i] : null));
    const dashed = names.filter((n) => other[n]);
    const shadows = ghosts.filter((g) => names.includes(g.of));
    const colour = (n) => PALETTE[names.indexOf(n) % PALETTE.length];
    const opts = {
      ...size(),
      cursor: { drag: { x: false, y: false }, x: false, y: false, points: { show: false } },
      legend: { live: true },
      scales: {
        x: xExtent ? { time: false, range: (u, lo, hi) => { const a = Math.min(lo ?? xExtent[0], xExtent[0]); const b = Math.max(hi ?? xExtent[1], xExtent[1]); return b > a ? [a, b] : [a - 0.5, a + 0.5]; } } : { time: false },
        // control points may lie outside the curve they shape: the axis holds them too
        y: extent ? { range: (u, lo, hi) => uPlot.rangeNum(Math.min(lo ?? extent[0], extent[0]), Math.max(hi ?? extent[1], extent[1]), 0.1, true) } : {},
      },
      hooks: { draw: [() => marks.draw()] },
      axes: [{ ...AXIS, label: 't (s)', labelSize: 16, size: 36 }, { ...AXIS, size: 56, space: 20 }],
      series: [
        { label: 't', value: (u, v) => (v == null ? '–' : v.toFixed(3)) },
        // with control points drawn over it, a curve shows no sample dots (they would read as control points)
        ...names.map((n, i) => ({ label: n, stroke: PALETTE[i % PALETTE.length], width: 2, show: i < SHOWN, value: (u, v) => fmt(v), ...(extent ? { points: { show: false } } : {}) })),
        ...dashed.map((n) => {
          const i = names.indexOf(n);
          return { label: `${n} (compared)`, stroke: PALETTE[i % PALETTE.length], width: 1.5, dash: [6, 4], show: i < SHOWN, value: (u, v) => fmt(v) };
        }),
        ...shadows.map((g) => ({
          label: g.label, stroke: withAlpha(colour(g.of), 0.7), width: 1.5, dash: GHOST_DASHES[g.rank % GHOST_DASHES.length],
          show: names.indexOf(g.of) < SHOWN, value: (u, v) => fmt(v), points: { show: false },
        })),
      ],
    };
    chart = new uPlot(opts, [times, ...names.map((n) => column(series[n])), ...dashed.map((n) => other[n]), ...shadows.map((g) => column(g.values))], body);
    const over = chart.over;
    playhead = document.createElement('div');
    playhead.className = 'playhead';
    over.append(playhead);
    marks.attach(chart);
    over.addEventListener('mouseenter', () => { hovering = true; });
    over.addEventListener('mouseleave', () => { hovering = false; pressed = false; setTimeout(() => showTime(time)); });
    over.addEventListener('pointerdown', (e) => {
      if (e.shiftKey && canWindow()) { // shift+drag: a window, not a scrub
        selecting = { from: timeAt(e) };
        over.setPointerCapture(e.pointerId);
        return;
      }
      pressed = true;
      seekAt(e);
    });
    over.addEventListener('pointermove', (e) => {
      if (selecting) marks.set({ preview: clampWindow(selecting.from, timeAt(e), span()) });
      else if (pressed) seekAt(e);
    });
    const endSelect = (commit, e) => {
      if (!selecting) return;
      const w = commit ? clampWindow(selecting.from, timeAt(e), span()) : null;
      selecting = null;
      marks.set({ preview: null });
      if (w) onWindow(w);
    };
    over.addEventListener('pointerup', (e) => endSelect(true, e));
    over.addEventListener('pointercancel', (e) => endSelect(false, e));
    showTime(time);
  }

  window.addEventListener('pointerup', () => { pressed = false; });
  new ResizeObserver(() => { if (chart) { chart.setSize(size()); showTime(time); } }).observe(el);

  return {
    setSeries, showTime, marks,
    tools: el.querySelector('.plot-tools'),
    get chart() { return chart; }, get names() { return names; },
    colourOf: (n) => (names.includes(n) ? PALETTE[names.indexOf(n) % PALETTE.length] : PALETTE[0]),
  };
}

// The series of `motion` split by what they are: {forces, contacts, coordinates}.
export function splitSeries(motion) {
  const forces = {};
  const contacts = {};
  for (const [k, v] of Object.entries(motion?.forces ?? {})) (isContactSeries(k) ? contacts : forces)[k] = v;
  return { forces, contacts, coordinates: motion?.coordinates ?? {} };
}

// Another motion's series read at `times` (its own sample times may differ).
export function resampled(times, other, names) {
  const out = {};
  for (const [n, values] of Object.entries(names)) {
    if (values) out[n] = times.map((t) => sampleSeries(other.times, values, t));
  }
  return out;
}

// settings.ghosts: which ghosts are shown; onWindow / canWindow: the window a shift+drag selects;
// onKeyframe({coordinate, index, time, value}): a control point was dropped; canKeyframe():
// whether the current spec takes keyframes (else the markers are shown, not dragged).
// getSpec() / schemaOf(kind): the current spec and a kind's schema, for the curve editor;
// onCurveEdit({values, label}): a point moved, added or deleted (one command of the page).
export function createPlots(el, { bus, settings = {}, onSeek, onWindow, canWindow, onKeyframe, canKeyframe = () => true, getSpec = () => null, schemaOf = () => null, onCurveEdit = () => {} }) {
  el.innerHTML = '<div class="plot" data-plot="curves" hidden></div><div class="plot" data-plot="forces"></div><div class="plot" data-plot="contacts"></div><div class="plot" data-plot="coordinates"></div>';
  const common = { onSeek, onWindow, canWindow, onKeyframe };
  const curveBox = el.querySelector('[data-plot=curves]');
  const curveChart = createChart(curveBox, 'Curve editor', { onSeek, onCurve: (a) => curveAction(a) });
  const charts = {
    forces: createChart(el.querySelector('[data-plot=forces]'), 'Joint torques / forces', common),
    contacts: createChart(el.querySelector('[data-plot=contacts]'), 'Contact forces (N)', common),
    coordinates: createChart(el.querySelector('[data-plot=coordinates]'), 'Coordinates', common),
  };
  let motion = null;
  let compared = null;
  let pointsOf = null; // the coordinate whose control points are shown (the person's pick)
  el.querySelector('[data-plot=contacts]').hidden = true; // until a motion has contact forces
  el.dataset.count = '2';
  const countPlots = () => { el.dataset.count = String(el.querySelectorAll('.plot:not([hidden])').length); };

  // The curve editor: a picker of the spec's declared series, its points over the motion's series
  // of that name (what the task did with it; the spec's own values when there is no such motion).
  let curveKey = null;   // the series picked (declaredSeries' key)
  let selected = null;   // {key, index} of the selected point
  let curves = [];       // declaredSeries of the current spec
  // A press on a point selects it and focuses the plot (which outlives its chart's redraws): Delete
  // or Backspace then removes it.
  curveBox.tabIndex = -1;
  curveBox.addEventListener('keydown', (e) => {
    if ((e.key === 'Delete' || e.key === 'Backspace') && selected?.key === curveKey && !curveChart.marks.dragging) {
      e.preventDefault();
      curveAction({ type: 'delete', index: selected.index });
    }
  });
  curveChart.tools.addEventListener('change', (e) => { curveKey = e.target.value; selected = null; drawCurves(); });
  function drawCurves() {
    const spec = getSpec();
    curves = spec ? declaredSeries(schemaOf(spec.kind), spec) : [];
    curveBox.hidden = curves.length === 0;
    countPlots();
    if (!curves.length) { curveChart.marks.set({ curve: null }); curveChart.setSeries([], {}); curveChart.tools.innerHTML = ''; return; }
    const s = curves.find((c) => c.key === curveKey) ?? curves[0];
    curveKey = s.key;
    curveChart.tools.innerHTML = `<label class="cp-pick">series <select aria-label="curve to edit">${curves.map((c) => `<option value="${esc(c.key)}"${c === s ? ' selected' : ''}>${esc(c.label)}</option>`).join('')}</select></label>`
      + '<span class="curve-hint">drag a point · double-click adds · right-click or Delete removes</span>';
    const points = seriesPoints(spec, s);
    const m = motion && motion.kind === spec.kind ? motion : null;
    const result = m && s.motion.name ? m[s.motion.group]?.[s.motion.name] : null;
    const times = result ? m.times : points.map((p) => p.time);
    const series = result ? { [`result: ${s.motion.name}`]: result } : { [s.label]: points.map((p) => p.value) };
    curveChart.marks.set({ curve: null });
    // room above and below the points, so one can be dragged past the others
    const [lo, hi] = pointsExtent(points) ?? [0, 0];
    const pad = 0.3 * (hi - lo) || 0.5 * Math.abs(hi) || 1;
    const [t0, t1] = pointsExtent([...points, ...(result ? [{ time: times[0] }, { time: times.at(-1) }] : [])], 'time');
    const margin = 0.03 * (t1 - t0 || 1); // the first and last points whole inside the plot
    curveChart.setSeries(times, series, {}, [], [lo - pad, hi + pad], [t0 - margin, t1 + margin]);
    const index = selected?.key === s.key && selected.index < points.length ? selected.index : null;
    curveChart.marks.set({ curve: { label: s.label, list: points, color: curveChart.colourOf(Object.keys(series)[0]), selected: index } });
  }
  function curveAction({ type, index, time, value }) {
    const spec = getSpec();
    const s = curves.find((c) => c.key === curveKey);
    if (!spec || !s) return;
    if (type === 'select') { selected = { key: s.key, index }; curveBox.focus({ preventScroll: true }); return; }
    const edit = type === 'move' ? moveEdit(spec, s, index, { time, value })
      : type === 'add' ? addEdit(spec, s, { time, value }, curves)
        : type === 'delete' ? deleteEdit(spec, s, index, curves) : null;
    if (!edit) {
      if (type === 'delete') bus.emit('error', { code: 'curve', message: `${s.label} keeps at least ${s.min} point${s.min === 1 ? '' : 's'}: this one cannot be deleted` });
      return;
    }
    selected = type === 'delete' ? null : { key: s.key, index: edit.index };
    onCurveEdit(edit); // the spec changes: drawn again on spec-changed
  }

  // Control points: a picker of the coordinate in the coordinate plot's title.
  const tools = charts.coordinates.tools;
  function drawPicker() {
    const names = controlPointCoordinates(motion);
    if (!names.includes(pointsOf)) pointsOf = names[0] ?? null;
    tools.innerHTML = names.length ? `<label class="cp-pick">control points of <select aria-label="control points of">${names.map((n) => `<option value="${esc(n)}"${n === pointsOf ? ' selected' : ''}>${esc(n)}</option>`).join('')}</select></label>` : '';
  }
  tools.addEventListener('change', (e) => { pointsOf = e.target.value; draw(); });

  function draw() {
    drawCurves();
    if (!motion) return;
    const mine = splitSeries(motion);
    const theirs = compared ? splitSeries(compared) : null;
    const ghosts = ghostSeries(motion, settings.ghosts);
    el.querySelector('[data-plot=contacts]').hidden = Object.keys(mine.contacts).length === 0;
    countPlots();
    drawPicker();
    const points = pointsOf ? controlPoints(motion, pointsOf) : [];
    const violations = violationMarks(motion.violated_constraints);
    for (const [k, chart] of Object.entries(charts)) {
      const other = theirs ? resampled(motion.times, compared, Object.fromEntries(Object.keys(mine[k]).map((n) => [n, theirs[k][n]]))) : {};
      const shown = k === 'coordinates' && points.length ? points : null;
      chart.marks.set({ seams: motion.seams ?? [], violations, points: null });
      chart.setSeries(motion.times, mine[k], other, ghosts[k], shown && valueExtent(shown));
      if (shown) chart.marks.set({ points: { coordinate: pointsOf, list: shown, color: chart.colourOf(pointsOf), editable: canKeyframe() } });
    }
  }

  // A new motion and its comparison come together: one redraw for both.
  let queued = false;
  // (Not in the middle of a drag on the curve editor: its redraw waits for the release.)
  const soon = () => {
    if (queued) return;
    queued = true;
    const run = () => { if (curveChart.marks.dragging) { setTimeout(run, 50); return; } queued = false; draw(); };
    queueMicrotask(run);
  };
  bus.on('motion', ({ motion: m }) => { motion = m; soon(); });
  bus.on('compare', (c) => { compared = c?.motion ?? null; soon(); });
  bus.on('ghosts', soon);
  bus.on('spec-changed', soon);
  bus.on('window', ({ window: w }) => { for (const c of Object.values(charts)) c.marks.set({ window: w }); });
  const all = [curveChart, ...Object.values(charts)];
  let playing = false;
  let time = 0;
  bus.on('playing', (p) => { playing = p; if (!p) for (const c of all) c.showTime(time); });
  bus.on('time', (t) => { time = t; for (const c of all) c.showTime(t, playing); });
  return { ...charts, curves: curveChart, get pointsOf() { return pointsOf; }, get curveSeries() { return curves; }, get curveKey() { return curveKey; } };
}

// uPlot charts of every series the Motion carries: joint torques and other applied forces (what
// the optimizer chose), contact forces (series named "contact:..."), and coordinates (what they
// did). The chart cursor is the timeline's playhead; pressing or dragging on a chart scrubs the
// timeline. A compared motion's series are drawn dashed beside the current ones.

import uPlot from 'uplot';
import { isContactSeries } from './contacts.js';
import { sampleSeries } from './playback.js';

const PALETTE = ['#ffb454', '#6cb6ff', '#5fd38d', '#f47c7c', '#c79bff', '#4dd4d4', '#e6d36a', '#ff8ad8'];
const AXIS = { stroke: '#9aa4b2', grid: { stroke: '#262b33', width: 1 }, ticks: { stroke: '#323844', width: 1 } };
const SHOWN = 8; // series drawn at first; the legend turns the others on

const fmt = (v) => (v == null ? '–' : v.toPrecision(4));

// The playhead is a line of our own, moved by a transform every frame (the compositor alone
// redraws it); the legend's values follow at most LEGEND_HZ while playing, since each update
// lays out and paints every row of the legend.
const LEGEND_HZ = 10;

function createChart(el, title, { onSeek }) {
  el.innerHTML = `<div class="plot-title">${title}</div><div class="plot-body"></div>`;
  const body = el.querySelector('.plot-body');
  el.classList.add('empty');
  let chart = null;
  let playhead = null;
  let hovering = false;
  let pressed = false;
  let time = 0;
  let names = [];
  let legendAt = -Infinity;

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

  function seekAt(e) {
    const rect = chart.over.getBoundingClientRect();
    onSeek(chart.posToVal(e.clientX - rect.left, 'x'));
  }

  // series: {name: values}; other: {name: values} of the compared motion on the same times.
  function setSeries(times, series, other = {}) {
    chart?.destroy();
    chart = null;
    names = Object.keys(series);
    el.classList.toggle('empty', names.length === 0);
    if (names.length === 0) return;
    // A series one shorter than times (forces on intervals) is padded so uPlot accepts it.
    const column = (v) => times.map((_, i) => (i < v.length ? v[i] : null));
    const dashed = names.filter((n) => other[n]);
    const opts = {
      ...size(),
      cursor: { drag: { x: false, y: false }, x: false, y: false, points: { show: false } },
      legend: { live: true },
      scales: { x: { time: false } },
      axes: [{ ...AXIS, label: 't (s)', labelSize: 16, size: 36 }, { ...AXIS, size: 56, space: 20 }],
      series: [
        { label: 't', value: (u, v) => (v == null ? '–' : v.toFixed(3)) },
        ...names.map((n, i) => ({ label: n, stroke: PALETTE[i % PALETTE.length], width: 2, show: i < SHOWN, value: (u, v) => fmt(v) })),
        ...dashed.map((n) => {
          const i = names.indexOf(n);
          return { label: `${n} (compared)`, stroke: PALETTE[i % PALETTE.length], width: 1.5, dash: [6, 4], show: i < SHOWN, value: (u, v) => fmt(v) };
        }),
      ],
    };
    chart = new uPlot(opts, [times, ...names.map((n) => column(series[n])), ...dashed.map((n) => other[n])], body);
    const over = chart.over;
    playhead = document.createElement('div');
    playhead.className = 'playhead';
    over.append(playhead);
    over.addEventListener('mouseenter', () => { hovering = true; });
    over.addEventListener('mouseleave', () => { hovering = false; pressed = false; setTimeout(() => showTime(time)); });
    over.addEventListener('pointerdown', (e) => { pressed = true; seekAt(e); });
    over.addEventListener('pointermove', (e) => { if (pressed) seekAt(e); });
    showTime(time);
  }

  window.addEventListener('pointerup', () => { pressed = false; });
  new ResizeObserver(() => { if (chart) { chart.setSize(size()); showTime(time); } }).observe(el);

  return { setSeries, showTime, get chart() { return chart; }, get names() { return names; } };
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

export function createPlots(el, { bus, onSeek }) {
  el.innerHTML = '<div class="plot" data-plot="forces"></div><div class="plot" data-plot="contacts"></div><div class="plot" data-plot="coordinates"></div>';
  const charts = {
    forces: createChart(el.querySelector('[data-plot=forces]'), 'Joint torques / forces', { onSeek }),
    contacts: createChart(el.querySelector('[data-plot=contacts]'), 'Contact forces (N)', { onSeek }),
    coordinates: createChart(el.querySelector('[data-plot=coordinates]'), 'Coordinates', { onSeek }),
  };
  let motion = null;
  let compared = null;
  el.querySelector('[data-plot=contacts]').hidden = true; // until a motion has contact forces
  el.dataset.count = '2';

  function draw() {
    if (!motion) return;
    const mine = splitSeries(motion);
    const theirs = compared ? splitSeries(compared) : null;
    el.querySelector('[data-plot=contacts]').hidden = Object.keys(mine.contacts).length === 0;
    el.dataset.count = String(Object.keys(mine.contacts).length ? 3 : 2);
    for (const [k, chart] of Object.entries(charts)) {
      const other = theirs ? resampled(motion.times, compared, Object.fromEntries(Object.keys(mine[k]).map((n) => [n, theirs[k][n]]))) : {};
      chart.setSeries(motion.times, mine[k], other);
    }
  }

  // A new motion and its comparison come together: one redraw for both.
  let queued = false;
  const soon = () => { if (!queued) { queued = true; queueMicrotask(() => { queued = false; draw(); }); } };
  bus.on('motion', ({ motion: m }) => { motion = m; soon(); });
  bus.on('compare', (c) => { compared = c?.motion ?? null; soon(); });
  let playing = false;
  let time = 0;
  bus.on('playing', (p) => { playing = p; if (!p) for (const c of Object.values(charts)) c.showTime(time); });
  bus.on('time', (t) => { time = t; for (const c of Object.values(charts)) c.showTime(t, playing); });
  return charts;
}

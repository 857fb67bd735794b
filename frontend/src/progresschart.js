// A small chart of a running solve: objective (left axis) and constraint violation (right axis,
// log scale) per iteration, from the job's progress events.

import uPlot from 'uplot';

const AXIS = { stroke: '#9aa4b2', grid: { stroke: '#262b33', width: 1 }, ticks: { show: false }, font: '10px system-ui' };

// Progress events -> uPlot columns [iterations, objective, violation]; repeated iterations (a
// replayed event) keep the latest, a violation of 0 is not drawn on the log axis.
export function progressColumns(events) {
  const byIteration = new Map();
  for (const p of events) if (Number.isFinite(p?.iteration)) byIteration.set(p.iteration, p);
  const its = [...byIteration.keys()].sort((a, b) => a - b);
  const num = (v, positive) => (Number.isFinite(v) && (!positive || v > 0) ? v : null);
  return [its, its.map((i) => num(byIteration.get(i).objective, false)), its.map((i) => num(byIteration.get(i).constraint_violation, true))];
}

// The violation axis's range: whole decades around the positive values, never empty or reaching 0 (uPlot's log
// axis split an empty or denormal range into an array too long to make, "Invalid array length", when every
// violation of an elastic solve was 0 or a solver reported 1e-320).
export function logRange(min, max) {
  const FLOOR = 1e-16;
  const top = Number.isFinite(max) && max > 0 ? Math.max(max, FLOOR) : 1;
  const bottom = Number.isFinite(min) && min > 0 ? Math.max(min, FLOOR) : Math.min(top, 1e-12);
  const lo = 10 ** Math.floor(Math.log10(Math.min(bottom, top)));
  const hi = Math.max(10 ** Math.ceil(Math.log10(top)), lo * 10);
  return [lo, hi];
}

export function createProgressChart(el) {
  let events = [];
  let chart = null;
  let pending = false;

  function build() {
    const width = Math.max(el.clientWidth, 200);
    chart = new uPlot({
      width, height: 110,
      legend: { show: true, live: false },
      cursor: { show: false },
      scales: { x: { time: false }, v: { distr: 3, range: (u, min, max) => logRange(min, max) } },
      axes: [
        { ...AXIS, size: 22 },
        { ...AXIS, scale: 'y', size: 44 },
        { ...AXIS, scale: 'v', side: 1, size: 44, grid: { show: false }, values: (u, splits) => splits.map((v) => (v == null ? '' : v.toExponential(0))) },
      ],
      series: [
        { label: 'iteration' },
        { label: 'objective', stroke: '#ffb454', width: 1.5, scale: 'y', points: { show: false } },
        { label: 'violation', stroke: '#6cb6ff', width: 1.5, scale: 'v', points: { show: false } },
      ],
    }, progressColumns(events), el);
  }

  // Redraws at most once a frame however fast the events come.
  function redraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      el.hidden = events.length === 0;
      if (events.length === 0) return;
      if (!chart) build(); else chart.setData(progressColumns(events));
    });
  }

  return {
    reset() { events = []; chart?.destroy(); chart = null; el.innerHTML = ''; redraw(); },
    add(p) { events.push(p); redraw(); },
    get length() { return events.length; },
  };
}

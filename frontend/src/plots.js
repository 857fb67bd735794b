// uPlot charts of every series the Motion carries: its forces (what the optimizer chose) and
// its coordinates (what they did). The chart cursor is the timeline's playhead; pressing or
// dragging on a chart scrubs the timeline.

import uPlot from 'uplot';

const PALETTE = ['#ffb454', '#6cb6ff', '#5fd38d', '#f47c7c', '#c79bff', '#4dd4d4', '#e6d36a', '#ff8ad8'];
const AXIS = { stroke: '#9aa4b2', grid: { stroke: '#262b33', width: 1 }, ticks: { stroke: '#323844', width: 1 } };

function createChart(el, title, { onSeek }) {
  el.innerHTML = `<div class="plot-title">${title}</div><div class="plot-body"></div>`;
  const body = el.querySelector('.plot-body');
  el.classList.add('empty');
  let chart = null;
  let hovering = false;
  let pressed = false;
  let time = 0;

  const size = () => ({ width: Math.max(body.clientWidth, 100), height: Math.max(el.clientHeight - 52, 80) });

  function showTime(t) {
    time = t;
    if (!chart || hovering) return;
    chart.setCursor({ left: chart.valToPos(t, 'x'), top: chart.over.clientHeight / 2 });
  }

  function seekAt(e) {
    const rect = chart.over.getBoundingClientRect();
    onSeek(chart.posToVal(e.clientX - rect.left, 'x'));
  }

  function setSeries(times, series) {
    chart?.destroy();
    chart = null;
    const names = Object.keys(series);
    el.classList.toggle('empty', names.length === 0);
    if (names.length === 0) return;
    // A series one shorter than times (forces on intervals) is padded so uPlot accepts it.
    const column = (v) => times.map((_, i) => (i < v.length ? v[i] : null));
    const opts = {
      ...size(),
      cursor: { drag: { x: false, y: false }, y: false, points: { size: 7 } },
      legend: { live: true },
      scales: { x: { time: false } },
      axes: [{ ...AXIS, label: 't (s)', labelSize: 16, size: 36 }, { ...AXIS, size: 56, space: 20 }],
      series: [
        { label: 't', value: (u, v) => (v == null ? '–' : v.toFixed(3)) },
        ...names.map((n, i) => ({ label: n, stroke: PALETTE[i % PALETTE.length], width: 2, value: (u, v) => (v == null ? '–' : v.toPrecision(4)) })),
      ],
    };
    chart = new uPlot(opts, [times, ...names.map((n) => column(series[n]))], body);
    const over = chart.over;
    over.addEventListener('mouseenter', () => { hovering = true; });
    over.addEventListener('mouseleave', () => { hovering = false; pressed = false; setTimeout(() => showTime(time)); });
    over.addEventListener('pointerdown', (e) => { pressed = true; seekAt(e); });
    over.addEventListener('pointermove', (e) => { if (pressed) seekAt(e); });
    showTime(time);
  }

  window.addEventListener('pointerup', () => { pressed = false; });

  new ResizeObserver(() => { if (chart) { chart.setSize(size()); showTime(time); } }).observe(el);

  return { setSeries, showTime, get chart() { return chart; } };
}

export function createPlots(el, { bus, onSeek }) {
  el.innerHTML = '<div class="plot" data-plot="forces"></div><div class="plot" data-plot="coordinates"></div>';
  const forces = createChart(el.querySelector('[data-plot=forces]'), 'Forces / torques', { onSeek });
  const coords = createChart(el.querySelector('[data-plot=coordinates]'), 'Coordinates', { onSeek });

  bus.on('motion', ({ motion: m }) => {
    forces.setSeries(m.times, m.forces ?? {});
    coords.setSeries(m.times, m.coordinates ?? {});
  });
  bus.on('time', (t) => { forces.showTime(t); coords.showTime(t); });
  return { forces, coords };
}

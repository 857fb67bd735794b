// What a plot draws over its curves, in one layer inside uPlot's plotting area: the seams of a
// composed motion (labelled vertical lines), the instants of violated constraints (red lines; the
// timeline's ticks under them name them and seek), the selected spacetime window (a band, and its
// preview while shift+dragging), and, on the coordinate plot of a control-point solution, the
// chosen coordinate's control points and control polygon. A control point is dragged
// vertically; its release is one call of onKeyframe (the page turns it into one spec edit).
// On the curve editor's plot, the points of a series of the spec (curveedit.js): a point is
// dragged in time and value, a double-click on the plot adds one, a right-click on a point or
// Delete with one selected deletes it; each is one call of onCurve({type, index, time, value})
// (and a press on a point {type: 'select', index}).
// Positions come from the chart's scales, redrawn on uPlot's `draw` hook (new data, resize).

import { clampTime } from './curveedit.js';

const SVG = 'http://www.w3.org/2000/svg';
const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const MOVED_PX = 2; // a press that moves less is a click, not a drag

export function createPlotMarks({ onKeyframe = () => {}, onCurve = () => {} } = {}) {
  let chart = null;
  let layer = null;
  // seams: [{time, label}]; violations: [{time, title}]; window / preview: {t0, t1} | null;
  // points: {coordinate, list, color, editable} | null; curve: {label, list: [{time, value}], color, selected} | null
  const marks = { seams: [], violations: [], window: null, preview: null, points: null, curve: null };
  let drag = null; // {index, y0, value}
  let cdrag = null; // a curve point being dragged: {index, x0, y0, time, value, moved}

  function attach(u) {
    chart = u;
    layer = document.createElement('div');
    layer.className = 'plot-marks';
    u.over.append(layer);
    // Listeners on the layer (it keeps the captured pointer) survive redraws of its content.
    layer.addEventListener('pointerdown', pressPoint);
    layer.addEventListener('pointermove', movePoint);
    layer.addEventListener('pointerup', () => release(true));
    layer.addEventListener('pointercancel', () => release(false));
    layer.addEventListener('pointerdown', pressCurve);
    layer.addEventListener('pointermove', moveCurve);
    layer.addEventListener('pointerup', () => releaseCurve(true));
    layer.addEventListener('pointercancel', () => releaseCurve(false));
    layer.addEventListener('contextmenu', (e) => {
      const dot = e.target.closest?.('.curve-point');
      if (!dot || !marks.curve) return;
      e.preventDefault();
      onCurve({ type: 'delete', index: Number(dot.dataset.index) });
    });
    u.over.addEventListener('dblclick', (e) => {
      if (!marks.curve || e.target.closest?.('.curve-point')) return;
      const r = u.over.getBoundingClientRect();
      onCurve({ type: 'add', time: u.posToVal(e.clientX - r.left, 'x'), value: u.posToVal(e.clientY - r.top, 'y') });
    });
    draw();
  }

  const x = (t) => chart.valToPos(t, 'x');
  const y = (v) => chart.valToPos(v, 'y');

  function draw() {
    // uPlot draws once while it is being built, before attach(): nothing to place yet
    if (!chart || !layer || !Number.isFinite(chart.scales.x.min) || !Number.isFinite(chart.scales.y?.min)) return;
    const w = chart.over.clientWidth;
    const h = chart.over.clientHeight;
    const band = (win, cls) => (win ? `<div class="${cls}" style="left:${x(win.t0)}px;width:${Math.max(x(win.t1) - x(win.t0), 1)}px"></div>` : '');
    let html = band(marks.window, 'window-band') + band(marks.preview, 'window-band preview');
    for (const s of marks.seams) {
      const px = x(s.time);
      if (px < -1 || px > w + 1) continue;
      html += `<div class="seam-line" style="left:${px}px" data-time="${s.time}"><span class="seam-label">${esc(s.label)}</span></div>`;
    }
    for (const v of marks.violations) {
      const px = x(v.time);
      if (px >= -1 && px <= w + 1) html += `<div class="violation-line" style="left:${px}px" data-time="${v.time}" title="${esc(v.title)}"></div>`;
    }
    layer.innerHTML = html + pointsSvg(w, h) + curveSvg(w, h);
  }

  function curveSvg(w, h) {
    const c = marks.curve;
    if (!c || !c.list.length) return '';
    const at = (i) => (cdrag && cdrag.index === i ? cdrag : c.list[i]);
    const xy = c.list.map((_, i) => [x(at(i).time), y(at(i).value)]);
    const dots = xy.map(([cx, cy], i) => `<circle class="curve-point${c.selected === i ? ' selected' : ''}${cdrag?.index === i ? ' dragging' : ''}" data-index="${i}" cx="${cx}" cy="${cy}" r="5">`
      + `<title>${esc(c.label)} point ${i + 1}: t = ${at(i).time.toFixed(3)} s, ${at(i).value.toPrecision(4)} (drag to move; right-click or Delete removes)</title></circle>`).join('');
    const d = cdrag && cdrag.moved ? at(cdrag.index) : null;
    const readout = d ? `<text class="cp-readout" x="${Math.min(xy[cdrag.index][0] + 8, w - 110)}" y="${Math.max(xy[cdrag.index][1] - 8, 12)}">t ${d.time.toFixed(3)} s · ${d.value.toFixed(3)}</text>` : '';
    return `<svg class="cp-layer curve-layer" xmlns="${SVG}" width="${w}" height="${h}" style="--cp-color:${esc(c.color)}">`
      + `<polyline class="curve-line" points="${xy.map((q) => q.join(',')).join(' ')}"></polyline>${dots}${readout}</svg>`;
  }

  // Dragging a curve point: in time (kept between its neighbours) and value; one commit on release,
  // a press without a move selects it.
  function pressCurve(e) {
    const dot = e.target.closest?.('.curve-point');
    if (!dot || !marks.curve) return;
    e.stopPropagation(); // not a press on the plot (which scrubs)
    if (e.button !== 0) { e.preventDefault(); return; } // right-click: the context menu deletes
    e.preventDefault();
    const index = Number(dot.dataset.index);
    const p = marks.curve.list[index];
    cdrag = { index, x0: e.clientX, y0: e.clientY, time: p.time, value: p.value, moved: false };
    marks.curve.selected = index;
    onCurve({ type: 'select', index }); // the page keeps the selection (Delete removes it)
    layer.setPointerCapture(e.pointerId);
    layer.classList.add('dragging', 'curve');
    draw();
  }
  function moveCurve(e) {
    if (!cdrag) return;
    const rect = chart.over.getBoundingClientRect();
    const px = Math.min(Math.max(e.clientX - rect.left, 0), rect.width);
    const py = Math.min(Math.max(e.clientY - rect.top, 0), rect.height);
    cdrag.moved ||= Math.hypot(e.clientX - cdrag.x0, e.clientY - cdrag.y0) >= MOVED_PX;
    if (cdrag.moved) {
      cdrag.time = clampTime(marks.curve.list, cdrag.index, chart.posToVal(px, 'x'));
      cdrag.value = chart.posToVal(py, 'y');
    }
    draw();
  }
  function releaseCurve(commit) {
    if (!cdrag) return;
    const d = cdrag;
    cdrag = null;
    layer.classList.remove('dragging', 'curve');
    draw();
    if (commit && d.moved) onCurve({ type: 'move', index: d.index, time: d.time, value: d.value });
  }

  function pointsSvg(w, h) {
    const p = marks.points;
    if (!p || !p.list.length) return '';
    const value = (i) => (drag && drag.index === i ? drag.value : p.list[i].value);
    const xy = p.list.map((pt, i) => [x(pt.time), y(value(i))]);
    const how = p.editable ? 'drag to set a keyframe' : 'this spec takes no keyframes';
    const dots = xy.map(([cx, cy], i) => `<circle class="cp-marker${p.editable ? '' : ' fixed'}${drag?.index === i ? ' dragging' : ''}" data-index="${i}" cx="${cx}" cy="${cy}" r="4.5">`
      + `<title>${esc(p.coordinate)} control point ${i + 1} at t = ${p.list[i].time.toFixed(3)} s: ${value(i).toPrecision(4)} (${how})</title></circle>`).join('');
    const readout = drag ? `<text class="cp-readout" x="${Math.min(xy[drag.index][0] + 8, w - 60)}" y="${Math.max(xy[drag.index][1] - 8, 12)}">${drag.value.toFixed(3)}</text>` : '';
    return `<svg class="cp-layer" xmlns="${SVG}" width="${w}" height="${h}" style="--cp-color:${esc(p.color)}">`
      + `<polyline class="cp-polygon" points="${xy.map((q) => q.join(',')).join(' ')}"></polyline>${dots}${readout}</svg>`;
  }

  // Dragging a control point: vertical only, clamped to the plotting area; one commit on release.
  function pressPoint(e) {
    const dot = e.target.closest?.('.cp-marker');
    if (!dot || !marks.points?.editable || e.button !== 0) return;
    e.preventDefault();
    e.stopPropagation(); // not a press on the plot (which scrubs)
    const index = Number(dot.dataset.index);
    drag = { index, y0: e.clientY, value: marks.points.list[index].value, moved: false };
    layer.setPointerCapture(e.pointerId);
    layer.classList.add('dragging');
    draw();
  }
  function movePoint(e) {
    if (!drag) return;
    const rect = chart.over.getBoundingClientRect();
    const py = Math.min(Math.max(e.clientY - rect.top, 0), rect.height);
    drag.moved ||= Math.abs(e.clientY - drag.y0) >= MOVED_PX;
    if (drag.moved) drag.value = chart.posToVal(py, 'y');
    draw();
  }
  function release(commit) {
    if (!drag) return;
    const d = drag;
    drag = null;
    layer.classList.remove('dragging');
    const p = marks.points;
    draw();
    if (commit && d.moved && p) onKeyframe({ coordinate: p.coordinate, index: d.index, time: p.list[d.index].time, value: d.value });
  }
  return {
    attach,
    detach() { chart = null; layer = null; drag = null; cdrag = null; },
    draw,
    set(partial) { Object.assign(marks, partial); draw(); },
    get marks() { return marks; },
    get dragging() { return drag !== null || cdrag !== null; },
  };
}

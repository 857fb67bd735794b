// What a plot draws over its curves, in one layer inside uPlot's plotting area: the seams of a
// composed motion (labelled vertical lines), the instants of violated constraints (red lines; the
// timeline's ticks under them name them and seek), the selected spacetime window (a band, and its
// preview while shift+dragging), and, on the coordinate plot of a control-point solution, the
// chosen coordinate's control points and control polygon. A control point is dragged
// vertically; its release is one call of onKeyframe (the page turns it into one spec edit).
// Positions come from the chart's scales, redrawn on uPlot's `draw` hook (new data, resize).

const SVG = 'http://www.w3.org/2000/svg';
const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const MOVED_PX = 2; // a press that moves less is a click, not a drag

export function createPlotMarks({ onKeyframe = () => {} } = {}) {
  let chart = null;
  let layer = null;
  // seams: [{time, label}]; violations: [{time, title}]; window / preview: {t0, t1} | null;
  // points: {coordinate, list, color, editable} | null
  const marks = { seams: [], violations: [], window: null, preview: null, points: null };
  let drag = null; // {index, y0, value}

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
    layer.innerHTML = html + pointsSvg(w, h);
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
    detach() { chart = null; layer = null; drag = null; },
    draw,
    set(partial) { Object.assign(marks, partial); draw(); },
    get marks() { return marks; },
    get dragging() { return drag !== null; },
  };
}

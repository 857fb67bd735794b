// Play, pause, single-step, scrub, speed and loop. The timeline owns the playhead: it advances
// it while playing (as a viewport animator, so frames stop when playback stops) and announces
// every move on the bus as `time`; the viewport and the plots follow. Under the scrubber, the
// spec's phases (phasestrip.js) on the same time axis, marks at moments of the motion (a control
// graph's transitions, named on hover; a composed motion's seams, named always; violated
// constraints, red, named on hover) that seek on a click, and the spacetime window a drag selects
// (windowstrip.js).

import { sampleIndex, sampleSeries, timeRange } from './playback.js';
import { createPhaseStrip } from './phasestrip.js';
import { createWindowStrip } from './windowstrip.js';

const SPEEDS = [0.1, 0.25, 0.5, 1, 2];

// Inline SVG: icon glyphs are missing from many system fonts (and from headless Chromium's).
const ICON = {
  back: '<svg viewBox="0 0 16 16"><path d="M3 2h2v12H3zM14 2v12L6 8z"/></svg>',
  fwd: '<svg viewBox="0 0 16 16"><path d="M11 2h2v12h-2zM2 2v12l8-6z"/></svg>',
  play: '<svg viewBox="0 0 16 16"><path d="M4 2v12l10-6z"/></svg>',
  pause: '<svg viewBox="0 0 16 16"><path d="M3 2h4v12H3zM9 2h4v12H9z"/></svg>',
};

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const fmt = (v) => (Number.isFinite(v) ? (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : v.toFixed(3)) : '–');

export function createTimeline(el, { bus, viewport, settings, onPhaseEdit = () => {}, onWindow = () => {}, onWindowSolve = () => {} }) {
  el.innerHTML = `
    <div class="timeline-row">
      <button class="icon" data-act="back" title="previous sample (,)" aria-label="previous sample">${ICON.back}</button>
      <button class="icon play" data-act="play" title="play / pause (space)" aria-label="play">${ICON.play}</button>
      <button class="icon" data-act="fwd" title="next sample (.)" aria-label="next sample">${ICON.fwd}</button>
      <input class="scrub" type="range" min="0" max="1" step="any" value="0" aria-label="time" disabled>
      <span class="time-readout">t = – s</span>
      <select class="speed" aria-label="playback speed" title="playback speed">${SPEEDS.map((v) => `<option value="${v}">${v}×</option>`).join('')}</select>
      <label class="loop" title="loop playback"><input type="checkbox" aria-label="loop"> loop</label>
    </div>
    <div class="phase-row"><div class="phase-track"></div></div>
    <div class="mark-row"><div class="mark-track" hidden></div></div>
    <div class="window-row"><div class="window-track" hidden></div></div>
    <div class="window-tools" hidden></div>
    <div class="sample-readout"></div>`;
  const playBtn = el.querySelector('[data-act=play]');
  const slider = el.querySelector('.scrub');
  const readout = el.querySelector('.time-readout');
  const values = el.querySelector('.sample-readout');
  const speed = el.querySelector('.speed');
  const loop = el.querySelector('.loop input');
  const strip = createPhaseStrip(el.querySelector('.phase-track'), { onCommit: onPhaseEdit });
  // The strip lies under the scrubber's track, so a phase boundary and the playhead line up.
  const phaseRow = el.querySelector('.phase-row');
  const markRow = el.querySelector('.mark-row');
  const markTrack = el.querySelector('.mark-track');
  const windowRow = el.querySelector('.window-row');
  const windows = createWindowStrip(el.querySelector('.window-track'), el.querySelector('.window-tools'), {
    onSelect: (w) => onWindow(w), onClear: () => onWindow(null), onSolve: () => onWindowSolve(),
  });
  bus.on('window', (w) => windows.set({ ...w, range }));
  function alignStrip() {
    const row = el.getBoundingClientRect();
    const r = slider.getBoundingClientRect();
    for (const band of [phaseRow, markRow, windowRow]) {
      band.style.paddingLeft = `${r.left - row.left}px`;
      band.style.paddingRight = `${row.right - r.right}px`;
    }
  }
  new ResizeObserver(alignStrip).observe(el);
  // The controls show the shared settings (lil-gui edits the same object).
  function showSettings() {
    if (!SPEEDS.includes(settings.timeScale)) {
      speed.querySelector('.custom')?.remove();
      speed.insertAdjacentHTML('beforeend', `<option class="custom" value="${settings.timeScale}">${settings.timeScale}×</option>`);
    }
    speed.value = String(settings.timeScale);
    loop.checked = settings.loop;
  }
  speed.addEventListener('change', () => { settings.timeScale = Number(speed.value); bus.emit('settings', settings); });
  loop.addEventListener('change', () => { settings.loop = loop.checked; bus.emit('settings', settings); });
  bus.on('settings', showSettings);
  showSettings();

  let motion = null;
  let range = { start: 0, end: 0 };
  let time = 0;
  let playing = false;
  let stopAnimator = null;

  let valuesAt = -Infinity;
  function showValues() {
    if (!motion) { values.textContent = ''; return; }
    // While playing, a few times a second is enough to read them (each update is a layout).
    const now = performance.now();
    if (playing && now - valuesAt < 100) return;
    valuesAt = now;
    const i = sampleIndex(motion.times, time);
    // The first few series only: this runs every frame, and the plots' legends show them all.
    const series = [...Object.entries(motion.coordinates ?? {}), ...Object.entries(motion.forces ?? {})];
    const shown = series.slice(0, 10).map(([k, v]) => `${k} = ${fmt(sampleSeries(motion.times, v, time))}`);
    if (series.length > 10) shown.push(`… ${series.length - 10} more in the plots`);
    values.textContent = [`sample ${i + 1}/${motion.times.length}`, ...shown].join('   ');
  }

  function setTime(t) {
    time = Math.min(Math.max(t, range.start), range.end);
    slider.value = String(time);
    readout.textContent = `t = ${time.toFixed(3)} / ${range.end.toFixed(3)} s`;
    showValues();
    bus.emit('time', time);
  }

  function advance(dt) {
    let t = time + dt * settings.timeScale;
    if (t > range.end) {
      const span = range.end - range.start;
      if (settings.loop && span > 0) t = range.start + ((t - range.start) % span);
      else { t = range.end; pause(); }
    }
    setTime(t);
  }

  function play() {
    if (!motion || playing) return;
    if (time >= range.end) setTime(range.start);
    playing = true;
    stopAnimator = viewport.addAnimator(advance);
    playBtn.innerHTML = ICON.pause;
    playBtn.setAttribute('aria-label', 'pause');
    bus.emit('playing', true);
  }

  function pause() {
    if (!playing) return;
    playing = false;
    stopAnimator?.();
    stopAnimator = null;
    playBtn.innerHTML = ICON.play;
    playBtn.setAttribute('aria-label', 'play');
    showValues(); // the values at the time it stopped, not the last few-times-a-second ones
    bus.emit('playing', false);
  }

  function step(n) {
    if (!motion) return;
    pause();
    const i = sampleIndex(motion.times, time + 1e-9);
    const j = Math.min(Math.max(i + n, 0), motion.times.length - 1);
    setTime(motion.times[j]);
  }

  // marks: [{time, label, title, color, kind}]; drawn as ticks in percent of the motion's span.
  let marks = [];
  function drawMarks() {
    const span = range.end - range.start;
    const shown = span > 0 ? marks.filter((m) => m.time >= range.start && m.time <= range.end) : [];
    markTrack.hidden = shown.length === 0;
    markTrack.innerHTML = shown.map((m) => `
      <div class="time-mark${m.kind ? ` ${esc(m.kind)}` : ''}" style="left:${(100 * (m.time - range.start)) / span}%;--mark-color:${esc(m.color ?? '#ffb454')}"
           data-time="${m.time}" title="${esc(m.title ?? m.label)}"><span class="mark-label">${esc(m.label)}</span></div>`).join('');
  }
  markTrack.addEventListener('click', (e) => {
    const mark = e.target.closest('.time-mark');
    if (mark) { pause(); setTime(Number(mark.dataset.time)); }
  });

  function setMotion(m) {
    motion = m;
    range = timeRange(m);
    drawMarks();
    strip.set(strip.phases, range);
    slider.min = String(range.start);
    slider.max = String(range.end);
    slider.disabled = false;
    setTime(range.start);
  }

  playBtn.addEventListener('click', () => (playing ? pause() : play()));
  el.querySelector('[data-act=back]').addEventListener('click', () => step(-1));
  el.querySelector('[data-act=fwd]').addEventListener('click', () => step(1));
  slider.addEventListener('pointerdown', () => pause());
  slider.addEventListener('input', () => { pause(); setTime(Number(slider.value)); });

  return {
    setMotion, setTime, play, pause, step, showSettings,
    setPhases: (phases) => strip.set(phases, range),
    setMarks: (list) => { marks = list ?? []; drawMarks(); },
    get phaseStrip() { return strip; },
    get windowStrip() { return windows; },
    toggle: () => (playing ? pause() : play()),
    get time() { return time; },
    get playing() { return playing; },
  };
}

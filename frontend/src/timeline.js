// Play, pause, single-step and scrub. The timeline owns the playhead: it advances it while
// playing (as a viewport animator, so frames stop when playback stops) and announces every
// move on the bus as `time`; the viewport and the plots follow.

import { sampleIndex, sampleSeries, timeRange } from './playback.js';

// Inline SVG: icon glyphs are missing from many system fonts (and from headless Chromium's).
const ICON = {
  back: '<svg viewBox="0 0 16 16"><path d="M3 2h2v12H3zM14 2v12L6 8z"/></svg>',
  fwd: '<svg viewBox="0 0 16 16"><path d="M11 2h2v12h-2zM2 2v12l8-6z"/></svg>',
  play: '<svg viewBox="0 0 16 16"><path d="M4 2v12l10-6z"/></svg>',
  pause: '<svg viewBox="0 0 16 16"><path d="M3 2h4v12H3zM9 2h4v12H9z"/></svg>',
};

const fmt = (v) => (Number.isFinite(v) ? (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : v.toFixed(3)) : '–');

export function createTimeline(el, { bus, viewport, settings }) {
  el.innerHTML = `
    <div class="timeline-row">
      <button class="icon" data-act="back" title="previous sample (,)" aria-label="previous sample">${ICON.back}</button>
      <button class="icon play" data-act="play" title="play / pause (space)" aria-label="play">${ICON.play}</button>
      <button class="icon" data-act="fwd" title="next sample (.)" aria-label="next sample">${ICON.fwd}</button>
      <input class="scrub" type="range" min="0" max="1" step="any" value="0" aria-label="time" disabled>
      <span class="time-readout">t = – s</span>
    </div>
    <div class="sample-readout"></div>`;
  const playBtn = el.querySelector('[data-act=play]');
  const slider = el.querySelector('.scrub');
  const readout = el.querySelector('.time-readout');
  const values = el.querySelector('.sample-readout');

  let motion = null;
  let range = { start: 0, end: 0 };
  let time = 0;
  let playing = false;
  let stopAnimator = null;

  function showValues() {
    if (!motion) { values.textContent = ''; return; }
    const i = sampleIndex(motion.times, time);
    const part = (obj) => Object.entries(obj ?? {}).map(([k, v]) => `${k} = ${fmt(sampleSeries(motion.times, v, time))}`);
    values.textContent = [`sample ${i + 1}/${motion.times.length}`, ...part(motion.coordinates), ...part(motion.forces)].join('   ');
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
    bus.emit('playing', false);
  }

  function step(n) {
    if (!motion) return;
    pause();
    const i = sampleIndex(motion.times, time + 1e-9);
    const j = Math.min(Math.max(i + n, 0), motion.times.length - 1);
    setTime(motion.times[j]);
  }

  function setMotion(m) {
    motion = m;
    range = timeRange(m);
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
    setMotion, setTime, play, pause, step,
    toggle: () => (playing ? pause() : play()),
    get time() { return time; },
    get playing() { return playing; },
  };
}

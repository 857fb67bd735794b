// Wires the areas of the screen together through the bus, owns the current spec and the
// command stack, and exposes a small hook on window for tests and the console.

import { Vector3 } from 'three';
import { createBus } from './bus.js';
import { api } from './api.js';
import { createCommandStack, replaceSpec, setSpecFields } from './commands.js';
import { createViewport } from './viewport.js';
import { createHandles } from './handles.js';
import { createTimeline } from './timeline.js';
import { createPlots } from './plots.js';
import { createJobsPanel } from './jobs.js';
import { createSpecEditor } from './spec.js';
import { createGui } from './gui.js';

// The seed's spacetime example: a particle from 0 to 1 m in 1 s with the least force.
const DEFAULT_SPEC = {
  kind: 'particle', mass: 1.0, start: 0.0, end: 1.0, duration: 1.0, steps: 60,
  rest_at_ends: true, gravity: 0.0, solver: 'ipopt',
};

const bus = createBus();
const settings = { timeScale: 1, loop: true, shadows: true, grid: true, trails: true };
const commands = createCommandStack();
let loadingJob = false; // true while a job from the history list replaces the spec

const state = {
  spec: DEFAULT_SPEC,
  lastSubmittedSpec: null,
  jobId: null,
  job: null,
  motion: null,
  motionJobId: null,
  time: 0,
  playing: false,
  error: null,
  get framesRendered() { return viewport.stats.framesRendered; },
};

// Every spec change goes through here; changes made by commands re-solve (see below).
const store = {
  get: () => state.spec,
  set(spec, reason) { state.spec = spec; bus.emit('spec-changed', { spec, reason }); },
};

const viewport = createViewport(document.getElementById('viewport'));
const handles = createHandles({
  viewport, bus,
  getSpec: () => state.spec,
  commit: (values, label) => commands.execute(setSpecFields(store, values, label)),
});
const timeline = createTimeline(document.getElementById('timeline'), { bus, viewport, settings });
createPlots(document.getElementById('plots'), { bus, onSeek: (t) => { timeline.pause(); timeline.setTime(t); } });
const editor = createSpecEditor(document.getElementById('spec'), { onSolve: solveFromEditor, defaultSpec: DEFAULT_SPEC });
const jobs = createJobsPanel(document.getElementById('jobs'), {
  bus,
  onSolve: solveFromEditor,
  onLoadJob: (job, motion) => {
    loadingJob = true; // its motion is at hand: no need to solve it again (undo and redo do)
    commands.execute(replaceSpec(store, job.spec, 'load job'));
    loadingJob = false;
    bus.emit('motion', { motion, job });
  },
});
createGui(document.getElementById('gui'), {
  settings,
  actions: {
    stepBack: () => timeline.step(-1),
    stepForward: () => timeline.step(1),
    frame: () => viewport.reframe(),
    setShadows: (on) => viewport.setShadows(on),
    setGrid: (on) => viewport.setGrid(on),
    setTrails: (on) => viewport.setTrails(on),
    undo: () => commands.undo(),
    redo: () => commands.redo(),
  },
});

function solve(spec) {
  state.lastSubmittedSpec = spec;
  return jobs.solve(spec).then((job) => {
    if (!job && !state.motion) viewport.setHint('No motion: the spec was not accepted (see the side panel).');
    return job;
  });
}

// Solve: text typed into the editor becomes one command (so it can be undone), which
// re-solves through spec-changed; an untouched editor just solves the current spec again.
function solveFromEditor() {
  if (!editor.dirty) return solve(state.spec);
  const r = editor.read();
  if (r.error) { editor.showErrors({ title: 'Not sent', message: r.error }); return null; }
  commands.execute(replaceSpec(store, r.spec, 'edit spec'));
  return null;
}

bus.on('spec-changed', ({ spec }) => {
  editor.setSpec(spec);
  handles.syncToSpec(spec);
  // Every edit (drag, text, undo, redo) re-solves, except loading a job that has its motion.
  if (!loadingJob) solve(spec);
});
bus.on('spec-errors', (e) => editor.showErrors(e && { ...e, title: 'The server refused this spec' }));
bus.on('job', (job) => {
  state.job = job;
  state.jobId = job.id;
  if (!state.motion && ['failed', 'cancelled'].includes(job.status)) viewport.setHint(`No motion: the job ${job.status}.`);
});
bus.on('motion', ({ motion, job }) => {
  try {
    viewport.setMotion(motion);
  } catch (err) {
    state.error = err.message;
    jobs.showError({ code: 'motion', message: `cannot play this motion: ${err.message}` });
    return;
  }
  viewport.setHint('');
  state.motion = motion;
  state.motionJobId = job.id;
  handles.setHandles(motion.handles ?? []);
  timeline.setMotion(motion);
  timeline.play();
});
bus.on('time', (t) => { state.time = t; viewport.seek(t); });
bus.on('playing', (p) => { state.playing = p; });

document.addEventListener('keydown', (e) => {
  if (e.target.closest?.('textarea, input, select')) return; // typing keeps its own keys
  if (e.key === ' ' && e.target.closest?.('button, summary')) return; // space presses a focused button
  const mod = e.ctrlKey || e.metaKey;
  const key = e.key.toLowerCase();
  if (mod && key === 'z' && !handles.dragging) { e.preventDefault(); if (e.shiftKey) commands.redo(); else commands.undo(); }
  else if (mod && key === 'y') { e.preventDefault(); commands.redo(); }
  else if (!mod && e.key === ' ') { e.preventDefault(); timeline.toggle(); }
  else if (!mod && e.key === ',') timeline.step(-1);
  else if (!mod && e.key === '.') timeline.step(1);
  else if (!mod && key === 'f') viewport.reframe();
});

const health = document.getElementById('health');
api.health()
  .then((h) => { health.textContent = `server ${h.status}`; health.dataset.ok = 'true'; })
  .catch((err) => { health.textContent = `server unreachable: ${err.message}`; health.dataset.ok = 'false'; });

editor.setSpec(state.spec);
// On load the default spec is solved once, so the page opens on a motion; ?autosolve=0 waits for Solve.
if (new URLSearchParams(location.search).get('autosolve') !== '0') {
  viewport.setHint('Solving the default particle spec (the page does this once on load)…');
  solve(state.spec);
} else {
  viewport.setHint('No motion yet: press Solve.');
  jobs.setStatus('idle', 'Press Solve to run the spec.');
}

// A small hook for tests and the console. Screen points are CSS pixels in page coordinates.
window.physanim = {
  state, bus, commands, settings, viewport,
  project: (xyz) => viewport.project(xyz),
  gizmoArrow: (axis = 'X') => { const w = handles.gizmoArrowWorld(axis); return w && viewport.project(w); },
  handlePositions: () => handles.positions(),
  selectHandle: (name) => handles.select(name),
  bodyPosition: (name) => viewport.bodies?.children.find((o) => o.userData.body === name)?.getWorldPosition(new Vector3()).toArray() ?? null,
  solve: () => solveFromEditor(),
  play: () => timeline.play(),
  pause: () => timeline.pause(),
  seek: (t) => { timeline.pause(); timeline.setTime(t); },
};

// The session: the current spec (edited only through commands), the server's task kinds and
// models, solving (every edit re-solves, warm-started from the current job when the kind's
// schema has a `warm_start` field), reopening a job (also from the URL /?job=ID), the motion
// compared with the current one (the one before the last edit, or a job picked), and the
// spacetime window: while one is selected, every edit re-solves only inside it (spacewindow.js);
// Solve solves the whole motion, and no solve carries a window that is not selected.

import { api, hasResult, isFinished } from './api.js';
import { replaceSpec } from './commands.js';
import { defaultSpec, formModel, hasField } from './schemaform.js';
import { findPhases } from './phases.js';
import { clampWindow, windowable, windowedSpec, withoutWindow } from './spacewindow.js';
import { timeRange } from './playback.js';

// The seed's spacetime example: a particle from 0 to 1 m in 1 s with the least force.
const DEFAULTS = {
  particle: { kind: 'particle', mass: 1.0, start: 0.0, end: 1.0, duration: 1.0, steps: 60, rest_at_ends: true, gravity: 0.0, solver: 'ipopt' },
};

export function createSession({ bus, commands, settings, viewport }) {
  const state = {
    spec: DEFAULTS.particle,
    lastSubmittedSpec: null,
    jobId: null,
    job: null,
    motion: null,
    motionJobId: null,
    compare: null,     // {motion, job, pinned}: the motion shown beside / as a ghost
    window: null,      // {t0, t1}: the selected spacetime window, or null
    tasks: null,       // GET /api/tasks, once loaded
    models: undefined, // GET /api/models: a list, or null when the server has none
    time: 0,
    playing: false,
    error: null,
    ready: false,
    get framesRendered() { return viewport.stats.framesRendered; },
  };
  const store = {
    get: () => state.spec,
    set(spec, reason) { state.spec = spec; bus.emit('spec-changed', { spec, reason }); },
  };
  const lastOfKind = new Map();  // kind -> the last spec of that kind this session
  const formModels = new Map();  // kind -> form model of its schema
  const modelDetails = new Map(); // model name -> GET /api/models/{name} (or null)
  let ui = null;
  let opening = false;           // true while a reopened job replaces the spec: no re-solve
  let whole = false;             // true while Solve's own edit (typed JSON) replaces the spec: no window

  const schemaOf = (kind) => state.tasks?.find((t) => t.kind === kind)?.spec_schema ?? null;
  function formOf(kind) {
    const schema = schemaOf(kind);
    if (!schema) return null;
    if (!formModels.has(kind)) {
      try { formModels.set(kind, formModel(schema)); } catch (err) { formModels.set(kind, null); bus.emit('error', { code: 'schema', message: `cannot build a form for ${kind}: ${err.message}` }); }
    }
    return formModels.get(kind);
  }
  function defaultFor(kind) {
    if (DEFAULTS[kind]) return DEFAULTS[kind];
    const schema = schemaOf(kind);
    return schema ? defaultSpec(schema) : { kind };
  }

  // --- the spacetime window ---------------------------------------------------------------
  const canWindow = () => windowable({ spec: state.spec, schema: schemaOf(state.spec.kind), motion: state.motion, jobId: state.motionJobId });
  const activeWindow = () => (state.window && canWindow() ? state.window : null);
  function showWindow() {
    bus.emit('window', { enabled: canWindow(), window: activeWindow() });
  }
  // w: {t0, t1} (kept inside the current motion) or null to clear.
  function setWindow(w) {
    state.window = w && state.motion ? clampWindow(w.t0, w.t1, timeRange(state.motion)) : null;
    showWindow();
  }

  // --- solving ----------------------------------------------------------------------------
  // window: {t0, t1} re-solves only that window of the current motion's job (the spec then names
  // that job in warm_start); otherwise the whole motion, never with a window.
  function solve(spec, { window = null } = {}) {
    let sent = withoutWindow(spec);
    if (window) {
      sent = windowedSpec(sent, window, state.motionJobId);
    } else if (settings.warmStart && hasField(schemaOf(spec.kind), 'warm_start') && state.motionJobId && state.motion?.kind === spec.kind && state.job?.id === state.motionJobId) {
      // Re-solve from where the current job ended: its primal and dual values seed the solver.
      sent = { ...sent, warm_start: state.motionJobId };
    }
    state.lastSubmittedSpec = sent;
    return ui.jobs.solve(sent).then((job) => {
      if (!job && !state.motion) viewport.setHint('No motion: the spec was not accepted (see the task panel).');
      return job;
    });
  }

  // Solve: text typed into the JSON editor becomes one command (so it can be undone), which
  // re-solves through spec-changed; otherwise the current spec is solved again.
  // Solve solves the whole motion, even while a window is selected.
  function solveFromPanel({ window = null } = {}) {
    const editor = ui.task.editor;
    if (ui.task.tab !== 'json' || !editor.dirty) return solve(state.spec, { window });
    const r = editor.read();
    if (r.error) { editor.showErrors({ title: 'Not sent', message: r.error }); return null; }
    whole = !window && !r.spec.window; // a window typed into the JSON is selected and used
    try { commands.execute(replaceSpec(store, r.spec, 'edit spec')); } finally { whole = false; }
    return null;
  }
  // Re-solve window: the current spec (or the JSON typed, as one command), inside the window only.
  const solveWindow = () => (activeWindow() ? solveFromPanel({ window: activeWindow() }) : null);

  function switchKind(kind) {
    if (kind === state.spec.kind) return;
    commands.execute(replaceSpec(store, lastOfKind.get(kind) ?? defaultFor(kind), `kind ${kind}`));
  }

  function showSpec(spec) {
    const model = formOf(spec.kind);
    ui.task.setSpec(spec, model);
    ui.handles.syncToSpec(spec);
    ui.timeline.setPhases(findPhases(model, spec));
    ui.poses.set(model, spec, state.motion, modelDetails.get(modelName(state.motion)) ?? null);
  }

  // --- the compared motion ------------------------------------------------------------------
  function showCompare() {
    const c = settings.compare !== 'off' ? state.compare : null;
    viewport.setCompare(c?.motion ?? null, settings.compare);
    bus.emit('compare', c);
  }

  // --- reopening and comparing jobs ---------------------------------------------------------
  // A reopened job's window (if it re-solved one) becomes the selection, not a field of the spec.
  function open({ job, motion }) {
    opening = true; // its motion is at hand: no need to solve it again (undo and redo do)
    try { commands.execute(replaceSpec(store, withoutWindow(job.spec), `open job ${job.id.slice(0, 8)}`)); } finally { opening = false; }
    ui.jobs.show(job);
    bus.emit('motion', { motion, job });
    setWindow(job.spec?.window ?? null);
  }

  function compareTwo(first, second) {
    open(first);
    state.compare = { ...second, pinned: true };
    if (settings.compare === 'off') { settings.compare = 'ghost'; bus.emit('settings', settings); }
    showCompare();
  }

  async function openById(id) {
    try {
      const job = await api.job(id);
      if (hasResult(job.status)) { open({ job, motion: await api.result(id) }); return; }
      opening = true;
      try { commands.execute(replaceSpec(store, withoutWindow(job.spec), `open job ${id.slice(0, 8)}`)); } finally { opening = false; }
      ui.jobs.follow(job); // still going: its motion comes when it finishes
      if (isFinished(job.status)) viewport.setHint(`Job ${id.slice(0, 8)} ${job.status}; it has no motion to play.`);
    } catch (err) {
      viewport.setHint(`Cannot open job ${id}: ${err.message}`);
      bus.emit('error', { code: 'open', message: `cannot open job ${id}: ${err.message}` });
    }
  }

  const modelName = (motion) => motion?.model?.name ?? null;
  // The full model (contact points, joints) when the server lists it: contact arrows and pose
  // previews use it. Asked only for models GET /api/models named, so no 404s are provoked.
  async function fetchModelDetail(name) {
    if (!name || modelDetails.has(name) || !state.models?.some((m) => m.name === name)) return;
    modelDetails.set(name, null);
    try { modelDetails.set(name, await api.model(name)); } catch { return; }
    if (modelName(state.motion) === name) {
      viewport.setModelDetail(modelDetails.get(name));
      bus.emit('model-detail', modelDetails.get(name));
      showSpec(state.spec);
    }
  }

  // --- events -----------------------------------------------------------------------------
  bus.on('spec-changed', ({ spec }) => {
    const typed = spec.window; // a window typed into the JSON becomes the selection
    if (typed) { spec = withoutWindow(spec); state.spec = spec; }
    lastOfKind.set(spec.kind, spec);
    showSpec(spec);
    if (typed) setWindow(typed); else showWindow();
    // Every edit (drag, field, slider, undo, redo) re-solves, except reopening a job; inside the
    // window while one is selected.
    if (!opening) solve(spec, { window: whole ? null : activeWindow() });
  });
  bus.on('spec-errors', (e) => ui.task.showErrors(e && { ...e, title: 'The server refused this spec' }));
  bus.on('job', (job) => {
    state.job = job;
    state.jobId = job.id;
    if (!state.motion && ['failed', 'cancelled'].includes(job.status)) viewport.setHint(`No motion: the job ${job.status}.`);
  });
  bus.on('motion', ({ motion, job }) => {
    const detail = modelDetails.get(modelName(motion)) ?? null;
    bus.emit('model-detail', detail);
    try {
      viewport.setModelDetail(detail);
      viewport.setMotion(motion);
    } catch (err) {
      state.error = err.message;
      ui.jobs.showError({ code: 'motion', message: `cannot play this motion: ${err.message}` });
      return;
    }
    // Before and after: the motion this one replaces is what it is compared with, unless a
    // comparison was picked from the jobs.
    if (state.motion && state.motion !== motion && !state.compare?.pinned) state.compare = { motion: state.motion, job: { id: state.motionJobId }, pinned: false };
    viewport.setHint('');
    state.motion = motion;
    state.motionJobId = job.id;
    showCompare();
    ui.handles.setHandles(motion.handles ?? []);
    ui.timeline.setMotion(motion);
    showSpec(state.spec);
    setWindow(state.window); // kept while it lies in the new motion (a window re-solve keeps the times)
    ui.timeline.play();
    if (job.id && job.status) history.replaceState(null, '', `?job=${encodeURIComponent(job.id)}`);
    fetchModelDetail(modelName(motion));
    // For bench/studio_bench.py: the motion, its plots (drawn after this handler) and a frame.
    setTimeout(() => requestAnimationFrame(() => performance.mark('physanim-motion-shown')));
  });

  async function loadCatalogue() {
    try {
      state.tasks = await api.tasks();
      ui.task.setTasks(state.tasks);
      showSpec(state.spec);
    } catch (err) {
      bus.emit('error', { code: 'tasks', message: `could not list the task kinds: ${err.message}` });
    }
    try { state.models = await api.models(); } catch { state.models = null; }
    ui.task.setModels(state.models);
    fetchModelDetail(modelName(state.motion));
  }

  function start() {
    const params = new URLSearchParams(location.search);
    showSpec(state.spec);
    loadCatalogue();
    const health = document.getElementById('health');
    api.health()
      .then((h) => { health.textContent = `server ${h.status}`; health.dataset.ok = 'true'; })
      .catch((err) => { health.textContent = `server unreachable: ${err.message}`; health.dataset.ok = 'false'; });
    // /?job=ID reopens that job; otherwise the default spec is solved once, so the page opens
    // on a motion (?autosolve=0 waits for Solve).
    if (params.get('job')) {
      viewport.setHint(`Opening job ${params.get('job').slice(0, 8)}…`);
      openById(params.get('job'));
    } else if (params.get('autosolve') !== '0') {
      viewport.setHint('Solving the default particle spec (the page does this once on load)…');
      solve(state.spec);
    } else {
      viewport.setHint('No motion yet: press Solve.');
      ui.jobs.setStatus('idle', 'Press Solve to run the spec.');
    }
  }

  return {
    state, store, defaultFor, schemaOf, formOf, solve, solveFromPanel, solveWindow, setWindow, canWindow, switchKind, open, openById, compareTwo, showCompare, start,
    attach(parts) { ui = parts; },
  };
}

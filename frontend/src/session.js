// The session: the current spec (edited only through commands), the server's task kinds and
// models, solving, reopening a job (also from the URL /?job=ID), the motion compared with the
// current one (the one before the last edit, or a job picked), and the spacetime window: while
// one is selected, every edit re-solves only inside it (spacewindow.js); Solve solves the whole
// motion, and no solve carries a window that is not selected.
//
// Solving only when asked: Solve always solves. An edit solves (warm-started from the current job
// when the kind's schema has a `warm_start` field) once the kind is live: a result of it was shown
// or it was solved this session; picking a kind shows its last result if there is one (this
// session's, else the newest on the server's jobs list) and solves nothing. An edit that lands on
// a spec some finished job already answered (undo, redo, a value typed back) reopens that job
// (specanswers.js) instead of solving it again. Hold keeps edits unsolved until it is released.

import { api, hasResult, isFinished } from './api.js';
import { replaceSpec } from './commands.js';
import { defaultSpec, formModel, hasField } from './schemaform.js';
import { findPhases } from './phases.js';
import { clampWindow, windowable, windowedSpec, withoutWindow } from './spacewindow.js';
import { timeRange } from './playback.js';
import { createSpecAnswers, latestResultOf } from './specanswers.js';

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
    compare: null,     // {motion, job, of, pinned}: the motion shown beside / as a ghost of job `of`
    window: null,      // {t0, t1}: the selected spacetime window, or null
    tasks: null,       // GET /api/tasks, once loaded
    models: undefined, // GET /api/models: a list, or null when the server has none
    time: 0,
    playing: false,
    error: null,
    hold: false,       // Hold: edits wait for Solve or for Hold's release
    held: 0,           // edits made while holding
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
  let forced = false;            // true while Solve's own edit replaces the spec: it solves, held or not
  const answers = createSpecAnswers(); // spec -> the finished job that answered it
  const sentSpecs = new Map();   // job id -> the spec this page sent for it
  const answering = new Map();   // job id -> the spec (as edited) it solves, until its motion arrives
  const live = new Set();        // kinds whose edits solve: shown a result, or solved this session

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
    } else if (settings.warmStart && hasField(schemaOf(spec.kind), 'warm_start') && state.motionJobId && state.motion?.kind === spec.kind && (state.job?.id == null || state.job.id === state.motionJobId)) {
      // Re-solve from where the current job ended: its primal and dual values seed the solver.
      sent = { ...sent, warm_start: state.motionJobId };
    }
    state.lastSubmittedSpec = sent;
    state.held = 0;
    live.add(spec.kind);
    return ui.jobs.solve(sent).then((job) => {
      if (job?.id) {
        sentSpecs.set(job.id, sent);
        if (!window) answering.set(job.id, spec); // a windowed answer holds an older motion's rest
      }
      if (!job && !state.motion) viewport.setHint('No motion: the spec was not accepted (its reasons are in the Task tab).');
      return job;
    });
  }

  // A finished job answers this spec: show it again, no solve. If the server no longer has it,
  // it answers nothing any more, and the spec is settled as any other.
  function reopen(id) {
    viewport.setHint('');
    const spec = state.spec;
    return ui.jobs.reopen(id).then((r) => {
      if (!r?.error) return r;
      answers.forget(id);
      if (state.spec === spec && live.has(spec.kind) && !state.hold) solve(spec);
      return null;
    });
  }

  // What an edit (or Hold's release) does with the spec now current: nothing while holding; the
  // job that already answered it when there is one; a solve once the kind is live; else it waits
  // for Solve. window: the selected spacetime window the solve would stay inside.
  function settle(spec, { window = null } = {}) {
    if (state.hold) {
      state.held += 1;
      ui.jobs.setStatus('held', `Holding ${state.held} edit${state.held === 1 ? '' : 's'}: release Hold or press Solve to run the spec.`);
      return;
    }
    const known = window ? null : answers.lookup(spec);
    if (known) {
      if (known !== state.motionJobId || state.jobId !== known) reopen(known);
      else ui.jobs.restate(); // back where it was (Hold released with nothing changed): say so
      return;
    }
    if (live.has(spec.kind)) { solve(spec, { window }); return; }
    ui.jobs.setStatus('idle', 'Edited, not solved yet: press Solve to run the spec.');
  }

  function setHold(on) {
    state.hold = Boolean(on);
    ui.jobs.setHold(state.hold);
    bus.emit('hold', state.hold);
    if (state.hold) return;
    const waiting = state.held > 0;
    state.held = 0;
    if (waiting) settle(state.spec, { window: activeWindow() });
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
    forced = true; // Solve's own edit solves, held or not, answered before or not
    try { commands.execute(replaceSpec(store, r.spec, 'edit spec')); } finally { whole = false; forced = false; }
    return null;
  }
  // Re-solve window: the current spec (or the JSON typed, as one command), inside the window only.
  const solveWindow = () => (activeWindow() ? solveFromPanel({ window: activeWindow() }) : null);

  // Picking a kind solves nothing: it shows that kind's last result if there is one (this
  // session's last spec of it when some job answered it, else the newest result of that kind on
  // the server's jobs list), else its last or default spec, waiting for Solve.
  function switchKind(kind) {
    if (kind === state.spec.kind) return;
    let spec = lastOfKind.get(kind) ?? null;
    let jobId = spec && answers.lookup(spec);
    if (!spec) {
      const job = latestResultOf(ui.history?.jobs, kind);
      if (job) {
        const { warm_start: _w, ...rest } = withoutWindow(job.spec); // a fresh start, not the old one's seed
        spec = rest;
        jobId = job.id;
        answers.record(spec, job.id);
      }
    }
    spec ??= defaultFor(kind);
    opening = true;
    try { commands.execute(replaceSpec(store, spec, `kind ${kind}`)); } finally { opening = false; }
    compareNext = 'clear';
    if (jobId) { reopen(jobId); return; }
    // Nothing of this kind to show: the other kind's figure goes, its running job and comparison with it.
    ui.jobs.clear('Not solved yet: press Solve to run this spec.');
    state.compare = null;
    showCompare();
    ui.handles.setHandles([]);
    ui.timeline.pause();
    setStale(true);
    viewport.setHint(`No ${kind} result yet: edit the spec and press Solve.`);
  }

  function showSpec(spec) {
    const model = formOf(spec.kind);
    ui.task.setSpec(spec, model);
    ui.handles.syncToSpec(spec);
    ui.timeline.setPhases(findPhases(model, spec));
    ui.poses.set(model, spec, state.motion, modelDetails.get(modelName(state.motion)) ?? null);
  }

  // The motion on screen is of another kind than the spec (a kind picked, not solved yet).
  function setStale(on) {
    viewport.setStale(on);
    bus.emit('stale', on);
  }

  // --- the compared motion ------------------------------------------------------------------
  // An explicit pair, both named over the view: the job on screen (solid) and the other one.
  function showCompare() {
    const c = settings.compare !== 'off' ? state.compare : null;
    viewport.setCompare(c?.motion ?? null, settings.compare);
    const name = (id) => (id ? `job ${String(id).slice(0, 8)}` : 'an unsaved motion');
    viewport.setCompareLabel(c ? `Comparing ${name(c.of)} (solid) with ${name(c.job?.id)} (${settings.compare === 'beside' ? 'translucent, beside it' : 'translucent ghost'})${c.pinned ? '' : ', the result before the last edit'}` : '');
    bus.emit('compare', c);
  }
  // A motion of another kind or character is no comparison: its ghost would stand in an unrelated scene.
  const sceneOf = (m) => JSON.stringify([m?.kind ?? null, m?.model?.name ?? null, Object.keys(m?.bodies ?? {})]);
  let compareNext = 'auto'; // 'clear' when the next motion is a job opened (history, a kind, a URL)

  // --- reopening and comparing jobs ---------------------------------------------------------
  // A reopened job's window (if it re-solved one) becomes the selection, not a field of the spec.
  function open({ job, motion }) {
    compareNext = 'clear';
    opening = true; // its motion is at hand: no need to solve it again
    try { commands.execute(replaceSpec(store, withoutWindow(job.spec), `open job ${job.id.slice(0, 8)}`)); } finally { opening = false; }
    if (!job.spec?.window) answers.record(state.spec, job.id); // undo back to it reopens it
    ui.jobs.show(job, motion);
    bus.emit('motion', { motion, job });
    setWindow(job.spec?.window ?? null);
  }

  function compareTwo(first, second) {
    open(first);
    state.compare = { ...second, of: first.job.id, pinned: true };
    if (settings.compare === 'off') { settings.compare = 'ghost'; bus.emit('settings', settings); }
    showCompare();
  }

  async function openById(id) {
    try {
      const job = await api.job(id);
      if (hasResult(job.status)) { open({ job, motion: await api.result(id) }); return; }
      opening = true;
      try { commands.execute(replaceSpec(store, withoutWindow(job.spec), `open job ${id.slice(0, 8)}`)); } finally { opening = false; }
      if (!job.spec?.window) answering.set(id, state.spec);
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
    // An edit (drag, field, slider, undo, redo) settles the spec (above), Solve's own edit solves;
    // inside the window while one is selected. Reopening a job and picking a kind solve nothing.
    const window = whole ? null : activeWindow();
    if (forced) solve(spec, { window });
    else if (!opening) settle(spec, { window });
  });
  // A spec another panel hands over (a tune job's tuned spec): one undoable edit, solved as edits are.
  bus.on('open-spec', ({ spec, label }) => commands.execute(replaceSpec(store, spec, label ?? 'open spec')));
  bus.on('spec-errors', (e) => ui.task.showErrors(e && { ...e, title: 'The server refused this spec' }));
  bus.on('job', (job) => {
    state.job = job;
    state.jobId = job.id;
    if (!state.motion && ['failed', 'cancelled'].includes(job.status)) viewport.setHint(`No motion: the job ${job.status}.`);
  });
  bus.on('motion', ({ motion, job }) => {
    // This job answers the spec it was sent for; the kind is live from now on.
    if (answering.has(job.id)) { answers.record(answering.get(job.id), job.id); answering.delete(job.id); }
    live.add(job.kind ?? motion.kind ?? state.spec.kind);
    if (job.id) state.lastSubmittedSpec = sentSpecs.get(job.id) ?? job.spec ?? state.lastSubmittedSpec;
    setStale(false);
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
    // Before and after: the motion this one replaces (an edit, undo, redo) is what it is compared
    // with, in the same scene only; a pair picked from the jobs lasts while its first job is on
    // screen; a job opened otherwise (history, a kind picked, a URL) clears the comparison.
    const replaced = state.motion && state.motion !== motion ? state.motion : null;
    if (compareNext === 'clear' || !replaced || sceneOf(replaced) !== sceneOf(motion)) {
      if (!(state.compare?.pinned && state.compare.of === job.id)) state.compare = null;
    } else if (!(state.compare?.pinned && state.compare.of === job.id)) {
      state.compare = { motion: replaced, job: { id: state.motionJobId }, of: job.id, pinned: false };
    }
    compareNext = 'auto';
    viewport.setHint('');
    state.motion = motion;
    state.motionJobId = job.id;
    showCompare();
    ui.handles.setHandles(motion.handles ?? [], motion.violated_constraints ?? []);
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
    state, store, defaultFor, schemaOf, formOf, solve, solveFromPanel, solveWindow, setWindow, canWindow, switchKind, open, openById, compareTwo, showCompare, start, setHold,
    get answers() { return answers; },
    attach(parts) { ui = parts; },
  };
}

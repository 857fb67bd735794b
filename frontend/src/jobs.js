// The job runner and its two places on the screen. The status strip (always in sight, at the top
// of the side panel): Solve, Cancel, Hold, the current job's status in words and any error. The
// Results tab: live solver progress (from the job's server-sent events: iteration, objective,
// constraint violation, and a chart of them) and the solver's report once it is done. One job
// is current at a time: solving again, or reopening a finished job, cancels the previous one if
// it is still running, and late events of a superseded job are ignored. Finished results are
// kept for a few jobs, so reopening one (undo, a kind picked again) costs no request. (The
// history of jobs is history.js.)

import { api, ApiError, hasResult, isFinished } from './api.js';
import { failedChecks, failedSentence, limitText, rowClass, validityFigure, validityRows, warnedChecks, warnedSentence } from './checks.js';
import { createProgressChart } from './progresschart.js';
import { tunedOf, tunedText } from './tuned.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const num = (v, digits = 4) => (v == null || !Number.isFinite(v) ? '–' : Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : Number(v.toPrecision(digits)).toString());

const STATUS_WORDS = {
  submitting: 'Submitting the spec…',
  queued: 'Queued, waiting for a worker.',
  running: 'Running: preparing the solver (a new structure is built first)…',
  succeeded: 'Solved.',
  infeasible: 'The solver stopped without satisfying every constraint; playing its last iterate.',
  failed: 'The job failed.',
  cancelled: 'Cancelled.',
  rejected: 'The server refused the spec: its reasons are beside the fields in the Task tab.',
  reopening: 'Reopening the job that holds this spec\'s answer…',
};
const KEPT = 8; // finished motions kept in memory for reopening

export { validityFigure }; // the unit a figure's name ends in, for figures without a check

// One sentence a person can act on: what the solver says about the motion on screen, and, for a
// motion the solver calls good, the server's checks it fails.
export function verdict(motion) {
  const s = motion?.solver ?? {};
  const status = s.status ?? 'unknown';
  const its = Number.isFinite(s.iterations) ? ` in ${s.iterations} iteration${s.iterations === 1 ? '' : 's'}` : '';
  const time = Number.isFinite(s.wall_time_s) ? ` (${num(s.wall_time_s, 3)} s)` : '';
  const violated = motion?.violated_constraints ?? [];
  const viol = Number.isFinite(s.constraint_violation) ? `, largest constraint violation ${num(s.constraint_violation)}` : '';
  // A simulation reports steps, not an optimizer's violation: its own words say what it did.
  // a failure outweighs a warning: the tail names the failures, or else the warnings
  const failed = status === 'succeeded' ? failedSentence(failedChecks(motion)) : '';
  const warned = status === 'succeeded' && !failed ? warnedSentence(warnedChecks(motion)) : '';
  const tail = failed ? `, but ${failed}` : warned ? `, with ${warned}` : '';
  if (status === 'succeeded' && !Number.isFinite(s.constraint_violation) && s.return_status) return `Done: ${s.return_status}${time}${tail || '.'}`;
  if (status === 'succeeded') return tail ? `Solved${its}${time}${tail}` : `Solved${its}${time}${viol}.`;
  if (status === 'infeasible') {
    return `Not every constraint could be met${its}${time}: ${violated.length ? `${violated.length} violated (listed below)` : `violation ${num(s.constraint_violation)}`}; the motion shown is the solver's last iterate.`;
  }
  return `The solver ended ${status}${its}${time}${viol}.`;
}

export function createJobsPanel(el, resultsEl, { bus, onSolve, onHold = () => {} }) {
  el.innerHTML = `
    <div class="row solve-row">
      <button class="primary" data-act="solve" title="submit the spec (Ctrl+Enter in the editor)">Solve</button>
      <button data-act="cancel" disabled>Cancel</button>
      <label class="hold" title="hold: edits are kept without solving until released or Solve"><input type="checkbox" aria-label="hold re-solving"> hold</label>
      <span class="status-badge" data-status="idle">idle</span>
    </div>
    <div class="status-text" role="status">Nothing solved yet.</div>
    <div class="muted warm" hidden></div>
    <div class="job-error" role="alert" hidden></div>`;
  resultsEl.innerHTML = `
    <div class="panel-title">Result <span class="hint results-job"></span></div>
    <div class="results-empty muted">No result yet: press Solve.</div>
    <div class="progress" hidden></div>
    <div class="progress-chart" hidden></div>
    <div class="verdict" hidden></div>
    <div class="tuned" hidden></div>
    <div class="solver-report" hidden></div>`;
  const $ = (s) => el.querySelector(s) ?? resultsEl.querySelector(s);
  const badge = $('.status-badge');
  const cancelBtn = $('[data-act=cancel]');
  const hold = $('.hold input');

  let current = null;     // the current job (latest known JSON)
  let stopFollow = null;
  let submissions = 0;    // a later Solve (or reopen) supersedes an earlier one still on its way
  const kept = new Map(); // job id -> its Motion, the last KEPT
  const chart = createProgressChart($('.progress-chart'));

  function keep(id, motion) {
    kept.delete(id);
    kept.set(id, motion);
    if (kept.size > KEPT) kept.delete(kept.keys().next().value);
  }

  // Said in red where a succeeded motion fails a check (the status stays the solver's).
  function sayVerdict(box, motion) {
    box.textContent = verdict(motion);
    const succeeded = motion?.solver?.status === 'succeeded';
    const failing = succeeded && failedChecks(motion).length > 0;
    box.classList.toggle('check-fail', failing);
    box.classList.toggle('check-warn', succeeded && !failing && warnedChecks(motion).length > 0);
  }

  function setStatus(status, words) {
    $('.status-text').classList.remove('check-fail', 'check-warn');
    badge.dataset.status = status;
    badge.textContent = status;
    $('.status-text').textContent = words ?? STATUS_WORDS[status] ?? status;
    cancelBtn.disabled = !(current && !isFinished(current.status) && status !== 'rejected');
  }

  // The warm start (or window) of the job on screen, beside its status.
  function showWarm(job) {
    const box = $('.warm');
    const w = job?.spec?.window;
    const from = job?.spec?.warm_start ? String(job.spec.warm_start).slice(0, 8) : null;
    box.hidden = !from;
    box.textContent = !from ? '' : w ? `window ${num(w.t0)}–${num(w.t1)} s of job ${from}, the rest held` : `warm start from job ${from}`;
  }

  function showProgress(p) {
    const box = $('.progress');
    if (!p) { box.hidden = true; return; }
    box.hidden = false;
    box.innerHTML = `iteration <b class="p-iteration">${p.iteration ?? '–'}</b> · objective <b class="p-objective">${num(p.objective)}</b> · violation <b class="p-violation">${num(p.constraint_violation)}</b>`
      + (p.message ? `<div class="muted">${esc(p.message)}</div>` : '');
  }

  function showError(err) {
    const box = $('.job-error');
    if (!err) { box.hidden = true; box.innerHTML = ''; return; }
    const details = err.details ? `<details><summary>details</summary><pre>${esc(JSON.stringify(err.details, null, 2))}</pre></details>` : '';
    box.innerHTML = `<b>${esc(err.code ?? 'error')}</b>: ${esc(err.message)}${details}`;
    box.hidden = false;
  }

  function showReport(motion, job) {
    const box = $('.solver-report');
    const said = $('.verdict');
    $('.results-job').textContent = motion && job?.id ? `job ${String(job.id).slice(0, 8)}` : '';
    $('.results-empty').hidden = Boolean(motion) || !$('.progress').hidden;
    if (!motion) { box.hidden = true; said.hidden = true; showTuned(null); return; }
    const s = motion.solver ?? {};
    sayVerdict(said, motion);
    said.dataset.status = s.status ?? '';
    said.hidden = false;
    const rows = [
      ['solver', `${esc(s.name)} · ${esc(s.return_status)}`],
      ['status', esc(s.status)],
      ['iterations', esc(s.iterations)],
      ['objective', num(s.objective, 6)],
      ['constraint violation', num(s.constraint_violation)],
      ['wall time', `${num(s.wall_time_s, 3)} s`],
    ];
    // validity rows: the server's unit, limit and verdict (pass, fail, or none: no limit known)
    const checks = validityRows(motion).map((r) => {
      const cls = rowClass(r);
      const limit = limitText(r);
      const why = r.passed === false && r.meaning ? `<div class="check-meaning">${esc(r.meaning)}</div>` : '';
      return `<tr class="validity-row ${cls}" data-figure="${esc(r.figure)}" title="${esc(r.figure)}${r.meaning ? ` (failing means: ${esc(r.meaning)})` : ''}">`
        + `<th>validity: ${esc(r.label)}</th><td>${num(r.value)}${r.unit ? ` ${esc(r.unit)}` : ''}`
        + `${limit ? ` <span class="check-limit">${esc(limit)}</span>` : ''}${why}</td></tr>`;
    }).join('');
    const violated = (motion.violated_constraints ?? []).map((c) => `<li><code>${esc(c.name)}</code>${c.time == null ? '' : ` at t = ${num(c.time, 3)} s`} by ${num(c.size)}</li>`).join('');
    box.innerHTML = `<table>${rows.map(([k, v]) => `<tr><th>${k}</th><td>${v}</td></tr>`).join('')}${checks}</table>`
      + (violated ? `<div class="violated">Violated constraints:<ul>${violated}</ul></div>` : '');
    box.hidden = false;
    showTuned(motion);
  }

  // A tune job's numbers, and its spec to run again (opened as an edit, undoable) or copied as JSON.
  function showTuned(motion) {
    const box = $('.tuned');
    const tuned = tunedOf(motion);
    box.hidden = !tuned;
    if (!tuned) { box.innerHTML = ''; return; }
    const rows = Object.entries(tuned.numbers).map(([k, v]) =>
      `<tr><th><code>${esc(k)}</code></th><td>${Array.isArray(v) ? v.map((x) => num(x)).join(', ') : num(v, 6)}</td></tr>`).join('');
    box.innerHTML = `<div class="panel-title">Tuned numbers</div><table>${rows}</table>
      <div class="row">${tuned.spec ? `<button data-act="open-tuned" title="the ${esc(tuned.spec.kind)} spec with these numbers, as an edit you can undo">Open the tuned ${esc(tuned.spec.kind)} spec</button>` : ''}
      <button data-act="copy-tuned" title="copy as JSON">Copy JSON</button></div>`;
    box.querySelector('[data-act=open-tuned]')?.addEventListener('click', () => bus.emit('open-spec', { spec: tuned.spec, label: 'tuned spec' }));
    box.querySelector('[data-act=copy-tuned]').addEventListener('click', () => {
      navigator.clipboard?.writeText(tunedText(tuned)).catch(() => { /* no clipboard (insecure origin): the table shows them */ });
    });
  }

  function update(job) {
    if (current?.id === job.id && job.progress == null && current.progress != null) job = { ...job, progress: current.progress };
    current = job;
    bus.emit('job', job);
    const p = job.progress;
    const words = job.status === 'running' && p ? `Solving… iteration ${p.iteration ?? '–'}, violation ${num(p.constraint_violation)}${p.message ? ` · ${p.message}` : ''}` : undefined;
    setStatus(job.status, words);
    showWarm(job);
    showProgress(p);
    showError(job.error);
  }

  async function finished(job) {
    update(job);
    bus.emit('job-finished', job);
    if (!hasResult(job.status)) return;
    try {
      const motion = await api.result(job.id);
      keep(job.id, motion);
      if (current?.id === job.id) bus.emit('motion', { motion, job });
    } catch (err) {
      showError({ code: 'result', message: `could not load the result: ${err.message}` });
    }
  }

  // The job on screen gives way to another: if it still runs, it is not wanted any more.
  function supersede(nextId = null) {
    if (current && current.id && current.id !== nextId && !isFinished(current.status)) {
      const old = current;
      api.cancel(old.id).catch(() => { /* it may have finished meanwhile */ });
    }
    stopFollow?.();
    stopFollow = null;
  }

  async function solve(spec) {
    supersede();
    current = null;
    bus.emit('spec-errors', null);
    showError(null);
    showProgress(null);
    showReport(null); // the report under the status is the current job's only
    chart.reset();
    setStatus('submitting');
    showWarm({ spec });
    // No job yet: nothing on screen is this solve's answer (tests and panels read state.job).
    bus.emit('job', { id: null, kind: spec.kind, status: 'submitting', spec });
    const submission = ++submissions;
    let job;
    try {
      job = await api.submit(spec);
    } catch (err) {
      if (submission !== submissions) return null;
      if (err instanceof ApiError && err.status === 422) {
        setStatus('rejected');
        bus.emit('job', { id: null, kind: spec.kind, status: 'rejected', spec });
        bus.emit('spec-errors', { message: err.message, detail: err.body?.detail });
      } else {
        setStatus('failed', `Could not submit: ${err.message}`);
        bus.emit('job', { id: null, kind: spec.kind, status: 'failed', spec });
      }
      return null;
    }
    if (submission !== submissions) {
      // Solve was pressed again while this one was on its way: it is not wanted any more.
      if (!isFinished(job.status)) api.cancel(job.id).catch(() => {});
      return job;
    }
    track(job);
    return job;
  }

  // Shows the job and follows its events until it has finished (then fetches its Motion).
  function track(job) {
    update(job);
    if (isFinished(job.status)) { finished(job); return; }
    const id = job.id;
    stopFollow = api.follow(id, {
      onProgress: (p) => { if (current?.id === id) { chart.add(p); update({ ...current, status: 'running', progress: p }); } },
      onJob: (j) => { if (current?.id === id) update(j); },
      onIterate: (iterate) => { if (current?.id === id) bus.emit('iterate', { iterate, job: current }); }, // iterates.js
      onStatus: (j) => { if (current?.id === id) finished(j); },
    });
  }

  // A finished job with a result becomes the current one again, without solving: its motion
  // from memory when kept, else from the server. Resolves to {job, motion}, or null when
  // something newer (a Solve, another reopen) took over meanwhile, or to {error} when it could
  // not be loaded (the server forgot it).
  async function reopen(id) {
    supersede(id);
    const submission = ++submissions;
    if (current?.id !== id) { current = null; showProgress(null); chart.reset(); showError(null); bus.emit('spec-errors', null); }
    setStatus('reopening', `Reopening job ${String(id).slice(0, 8)}, which holds this spec's answer…`);
    try {
      const [job, motion] = await Promise.all([api.job(id), kept.get(id) ?? api.result(id)]);
      if (submission !== submissions) return null;
      keep(id, motion);
      update(job);
      bus.emit('motion', { motion, job });
      return { job, motion };
    } catch (err) {
      if (submission !== submissions) return null;
      setStatus('failed', `Could not reopen job ${String(id).slice(0, 8)}: ${err.message}`);
      return { error: err };
    }
  }

  $('[data-act=solve]').addEventListener('click', () => onSolve());
  hold.addEventListener('change', () => onHold(hold.checked));
  cancelBtn.addEventListener('click', async () => {
    if (!current?.id) return;
    const id = current.id;
    try {
      const job = await api.cancel(id);
      // The job may have finished (and its status event arrived) while the cancel was on its way.
      if (current?.id === id && !isFinished(current.status)) update(job);
    } catch (err) {
      showError({ code: 'cancel', message: err.message });
    }
  });
  bus.on('motion', ({ motion, job }) => {
    showReport(motion, job);
    // The status line says what the solver says, not only "succeeded".
    if (current?.id && current.id === job?.id && hasResult(current.status)) sayVerdict($('.status-text'), motion);
  });

  // A job opened from the history (its motion at hand) or from a URL (follow: still going, or
  // its motion to fetch) becomes the current one.
  function show(job, motion = null) {
    supersede(job.id);
    ++submissions;
    chart.reset();
    if (motion) keep(job.id, motion);
    update(job);
  }
  function follow(job) {
    supersede(job.id);
    ++submissions;
    chart.reset();
    track(job);
  }

  // No job on screen (a kind picked that has no result yet): a running one is not wanted.
  function clear(words) {
    supersede();
    ++submissions;
    current = null;
    chart.reset();
    showProgress(null);
    showReport(null);
    showError(null);
    showWarm(null);
    bus.emit('spec-errors', null);
    setStatus('idle', words);
    bus.emit('job', { id: null, status: 'idle' });
  }

  // The current job's own status again, after a word about something else (holding, edited).
  function restate() {
    if (!current) return;
    const motion = hasResult(current.status) ? kept.get(current.id) : null;
    setStatus(current.status);
    if (motion) sayVerdict($('.status-text'), motion);
  }

  return {
    solve, reopen, show, follow, clear, restate, setStatus, showError,
    setHold(on) { hold.checked = on; },
    get current() { return current; }, get progressPoints() { return chart.length; },
  };
}

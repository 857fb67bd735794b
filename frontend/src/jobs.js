// The job panel: Solve and Cancel, the current job's status with live solver progress (from
// the job's server-sent events: iteration, objective, constraint violation, and a chart of
// them), the solver's own report once it is done, and any error in words. One job is current
// at a time: solving again cancels the previous one if it is still running, and late events of
// a superseded job are ignored. (The history of jobs is history.js.)

import { api, ApiError, hasResult, isFinished } from './api.js';
import { createProgressChart } from './progresschart.js';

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
  rejected: 'The server refused the spec (see the task panel).',
};

export function createJobsPanel(el, { bus, onSolve }) {
  el.innerHTML = `
    <div class="row solve-row">
      <button class="primary" data-act="solve" title="submit the spec (Ctrl+Enter in the editor)">Solve</button>
      <button data-act="cancel" disabled>Cancel</button>
      <span class="status-badge" data-status="idle">idle</span>
    </div>
    <div class="status-text">Nothing solved yet.</div>
    <div class="progress" hidden></div>
    <div class="progress-chart" hidden></div>
    <div class="solver-report" hidden></div>
    <div class="job-error" role="alert" hidden></div>`;
  const $ = (s) => el.querySelector(s);
  const badge = $('.status-badge');
  const cancelBtn = $('[data-act=cancel]');

  let current = null;     // the current job (latest known JSON)
  let stopFollow = null;
  let submissions = 0;    // a later Solve supersedes an earlier one still being submitted
  const chart = createProgressChart($('.progress-chart'));

  function setStatus(status, words) {
    badge.dataset.status = status;
    badge.textContent = status;
    $('.status-text').textContent = words ?? STATUS_WORDS[status] ?? status;
    cancelBtn.disabled = !(current && !isFinished(current.status) && status !== 'rejected');
  }

  function showProgress(p) {
    const box = $('.progress');
    if (!p) { box.hidden = true; return; }
    box.hidden = false;
    const w = current?.spec?.window;
    const warm = !current?.spec?.warm_start ? ''
      : w ? `<div class="muted warm">window ${num(w.t0)}–${num(w.t1)} s of job ${esc(String(current.spec.warm_start).slice(0, 8))}, the rest held</div>`
        : `<div class="muted warm">warm start from job ${esc(String(current.spec.warm_start).slice(0, 8))}</div>`;
    box.innerHTML = `iteration <b class="p-iteration">${p.iteration ?? '–'}</b> · objective <b class="p-objective">${num(p.objective)}</b> · violation <b class="p-violation">${num(p.constraint_violation)}</b>`
      + (p.message ? `<div class="muted">${esc(p.message)}</div>` : '') + warm;
  }

  function showError(err) {
    const box = $('.job-error');
    if (!err) { box.hidden = true; box.innerHTML = ''; return; }
    const details = err.details ? `<details><summary>details</summary><pre>${esc(JSON.stringify(err.details, null, 2))}</pre></details>` : '';
    box.innerHTML = `<b>${esc(err.code ?? 'error')}</b>: ${esc(err.message)}${details}`;
    box.hidden = false;
  }

  function showReport(motion) {
    const box = $('.solver-report');
    if (!motion) { box.hidden = true; return; }
    const s = motion.solver ?? {};
    const rows = [
      ['solver', `${esc(s.name)} · ${esc(s.return_status)}`],
      ['status', esc(s.status)],
      ['iterations', esc(s.iterations)],
      ['objective', num(s.objective, 6)],
      ['constraint violation', num(s.constraint_violation)],
      ['wall time', `${num(s.wall_time_s, 3)} s`],
      ...Object.entries(motion.validity ?? {}).map(([k, v]) => [`validity: ${esc(k)}`, num(v)]),
    ];
    const violated = (motion.violated_constraints ?? []).map((c) => `<li><code>${esc(c.name)}</code>${c.time == null ? '' : ` at t = ${num(c.time, 3)} s`} by ${num(c.size)}</li>`).join('');
    box.innerHTML = `<table>${rows.map(([k, v]) => `<tr><th>${k}</th><td>${v}</td></tr>`).join('')}</table>`
      + (violated ? `<div class="violated">Violated constraints:<ul>${violated}</ul></div>` : '');
    box.hidden = false;
  }

  function update(job) {
    if (current?.id === job.id && job.progress == null && current.progress != null) job = { ...job, progress: current.progress };
    current = job;
    bus.emit('job', job);
    const words = job.status === 'running' && job.progress ? `Solving… ${job.progress.message ?? ''}` : undefined;
    setStatus(job.status, words);
    showProgress(job.progress);
    showError(job.error);
  }

  async function finished(job) {
    update(job);
    bus.emit('job-finished', job);
    if (!hasResult(job.status)) return;
    try {
      const motion = await api.result(job.id);
      if (current?.id === job.id) bus.emit('motion', { motion, job });
    } catch (err) {
      showError({ code: 'result', message: `could not load the result: ${err.message}` });
    }
  }

  async function solve(spec) {
    if (current && !isFinished(current.status)) {
      const old = current;
      stopFollow?.();
      api.cancel(old.id).catch(() => { /* it may have finished meanwhile */ });
    }
    current = null;
    stopFollow = null;
    bus.emit('spec-errors', null);
    showError(null);
    showProgress(null);
    showReport(null); // the report under the status is the current job's only
    chart.reset();
    setStatus('submitting');
    const submission = ++submissions;
    let job;
    try {
      job = await api.submit(spec);
    } catch (err) {
      if (submission !== submissions) return null;
      if (err instanceof ApiError && err.status === 422) {
        setStatus('rejected');
        bus.emit('spec-errors', { message: err.message, detail: err.body?.detail });
      } else {
        setStatus('failed', `Could not submit: ${err.message}`);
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
      onStatus: (j) => { if (current?.id === id) finished(j); },
    });
  }

  $('[data-act=solve]').addEventListener('click', () => onSolve());
  cancelBtn.addEventListener('click', async () => {
    if (!current) return;
    const id = current.id;
    try {
      const job = await api.cancel(id);
      // The job may have finished (and its status event arrived) while the cancel was on its way.
      if (current?.id === id && !isFinished(current.status)) update(job);
    } catch (err) {
      showError({ code: 'cancel', message: err.message });
    }
  });
  bus.on('motion', ({ motion }) => showReport(motion));

  // A job opened from the history (its motion at hand) or from a URL (follow: still going, or
  // its motion to fetch) becomes the current one.
  function show(job) {
    stopFollow?.();
    stopFollow = null;
    chart.reset();
    update(job);
  }
  function follow(job) {
    stopFollow?.();
    stopFollow = null;
    chart.reset();
    track(job);
  }

  return { solve, show, follow, setStatus, showError, get current() { return current; }, get progressPoints() { return chart.length; } };
}

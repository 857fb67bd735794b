// The jobs panel: Solve and Cancel, the current job's status with live solver progress (from
// the job's server-sent events), the solver's own report once it is done, any error in words,
// and the most recent jobs. One job is current at a time: solving again cancels the previous
// one if it is still running, and late events of a superseded job are ignored.

import { api, ApiError, hasResult, isFinished } from './api.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const num = (v, digits = 4) => (v == null || !Number.isFinite(v) ? '–' : Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : Number(v.toPrecision(digits)).toString());

const STATUS_WORDS = {
  submitting: 'Submitting the spec…',
  queued: 'Queued, waiting for a worker.',
  running: 'Solving…',
  succeeded: 'Solved.',
  infeasible: 'The solver stopped without satisfying every constraint; playing its last iterate.',
  failed: 'The job failed.',
  cancelled: 'Cancelled.',
  rejected: 'The server refused the spec (see the editor).',
};

export function createJobsPanel(el, { bus, onSolve, onLoadJob }) {
  el.innerHTML = `
    <div class="row solve-row">
      <button class="primary" data-act="solve" title="submit the spec (Ctrl+Enter in the editor)">Solve</button>
      <button data-act="cancel" disabled>Cancel</button>
      <span class="status-badge" data-status="idle">idle</span>
    </div>
    <div class="status-text">Nothing solved yet.</div>
    <div class="progress" hidden></div>
    <div class="solver-report" hidden></div>
    <div class="job-error" role="alert" hidden></div>
    <details class="history"><summary>Recent jobs</summary><ol class="history-list"></ol></details>`;
  const $ = (s) => el.querySelector(s);
  const badge = $('.status-badge');
  const cancelBtn = $('[data-act=cancel]');

  let current = null;     // the current job (latest known JSON)
  let stopFollow = null;
  let submissions = 0;    // a later Solve supersedes an earlier one still being submitted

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
    box.innerHTML = `iteration <b>${p.iteration ?? '–'}</b> · objective <b>${num(p.objective)}</b> · violation <b>${num(p.constraint_violation)}</b>`
      + (p.message ? `<div class="muted">${esc(p.message)}</div>` : '');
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
    current = job;
    bus.emit('job', job);
    const words = job.status === 'running' && job.progress?.message ? `Solving… ${job.progress.message}` : undefined;
    setStatus(job.status, words);
    showProgress(job.progress);
    showError(job.error);
  }

  async function finished(job) {
    update(job);
    refreshHistory();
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
    update(job);
    if (isFinished(job.status)) { finished(job); return job; }
    const id = job.id;
    stopFollow = api.follow(id, {
      onProgress: (p) => { if (current?.id === id) update({ ...current, status: 'running', progress: p }); },
      onJob: (j) => { if (current?.id === id) update(j); },
      onStatus: (j) => { if (current?.id === id) finished(j); },
    });
    return job;
  }

  async function refreshHistory() {
    try {
      const { data } = await api.jobs(0, 8);
      $('.history-list').innerHTML = data.map((j) => `
        <li><button class="link" data-id="${esc(j.id)}" ${hasResult(j.status) ? '' : 'disabled'}>
          <span class="status-dot" data-status="${esc(j.status)}"></span>${esc(j.kind)} · ${esc(j.status)}
          <span class="muted">${esc(j.id.slice(0, 8))} · ${esc((j.created_at ?? '').slice(11, 19))}</span></button></li>`).join('');
    } catch { /* the list is a convenience; the current job's panel says what matters */ }
  }

  $('.history-list').addEventListener('click', async (e) => {
    const id = e.target.closest('button[data-id]')?.dataset.id;
    if (!id) return;
    try {
      const [job, motion] = await Promise.all([api.job(id), api.result(id)]);
      stopFollow?.();
      update(job);
      onLoadJob(job, motion);
    } catch (err) {
      showError({ code: 'load', message: `could not load job ${id}: ${err.message}` });
    }
  });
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
  refreshHistory();

  return { solve, setStatus, showError, refreshHistory, get current() { return current; } };
}

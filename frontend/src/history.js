// The jobs panel: the server's job history, newest first, with status, run time and objective;
// "open" reopens a result (its spec becomes the current spec, its motion plays); ticking two
// jobs and pressing Compare plays the first and shows the second beside it or as a ghost.

import { api, hasResult } from './api.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const PAGE = 10;
const KNOWN = 50; // jobs fetched, whatever is shown

export function objectiveText(v) {
  if (v == null || !Number.isFinite(v)) return '–';
  return Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : Number(v.toPrecision(4)).toString();
}

// Seconds a job ran (or has been running), from its timestamps; null before it started.
export function runTime(job, now = Date.now()) {
  if (!job.started_at) return null;
  const end = job.finished_at ? Date.parse(job.finished_at) : now;
  return Math.max(0, (end - Date.parse(job.started_at)) / 1000);
}

export function createHistory(el, { bus, onOpen, onCompare }) {
  el.innerHTML = `
    <div class="panel-title">Jobs <span class="hint">history on this server</span></div>
    <ol class="history-list" aria-label="jobs"></ol>
    <div class="row">
      <button data-act="compare" disabled title="tick two jobs with a result">Compare 2</button>
      <button data-act="more">More</button>
      <button data-act="refresh" title="reload the list">Refresh</button>
      <span class="muted history-count"></span>
    </div>
    <div class="history-error muted" hidden></div>`;
  const list = el.querySelector('.history-list');
  const compareBtn = el.querySelector('[data-act=compare]');
  let jobs = [];
  let limit = PAGE;
  let picked = [];       // ids ticked for comparing, in the order ticked
  let currentId = null;
  let timer = null;

  function draw() {
    list.innerHTML = jobs.slice(0, limit).map((j) => {
      const rt = runTime(j);
      const can = hasResult(j.status);
      return `<li data-id="${esc(j.id)}" class="${j.id === currentId ? 'current' : ''}">
        <input type="checkbox" data-pick="${esc(j.id)}" ${can ? '' : 'disabled'} ${picked.includes(j.id) ? 'checked' : ''} aria-label="compare job ${esc(j.id.slice(0, 8))}">
        <span class="status-dot" data-status="${esc(j.status)}"></span>
        <span class="h-main"><b>${esc(j.kind)}</b> <span class="h-status">${esc(j.status)}</span>
          <span class="muted">obj ${objectiveText(j.progress?.objective)} · ${rt === null ? '–' : `${rt.toFixed(2)} s`}</span><br>
          <span class="muted">${esc(j.id.slice(0, 8))} · ${esc(new Date(j.created_at).toLocaleTimeString())}</span></span>
        <button class="link" data-open="${esc(j.id)}" ${can ? '' : 'disabled'}>open</button></li>`;
    }).join('') || '<li class="muted">No jobs yet.</li>';
    compareBtn.disabled = picked.length !== 2;
  }

  async function refresh() {
    clearTimeout(timer);
    timer = null;
    try {
      // More than are shown: picking a kind looks here for its last result (specanswers.js).
      const { data, count } = await api.jobs(0, Math.max(limit, KNOWN));
      jobs = data;
      el.querySelector('.history-count').textContent = `${Math.min(limit, data.length)} of ${count}`;
      el.querySelector('[data-act=more]').disabled = limit >= count;
      el.querySelector('.history-error').hidden = true;
      draw();
    } catch (err) {
      const box = el.querySelector('.history-error');
      box.textContent = `could not list the jobs: ${err.message}`;
      box.hidden = false;
    }
  }
  // Many events may ask for a refresh at once (submitted, progress, finished): one request.
  const soon = () => { if (timer === null) timer = setTimeout(refresh, 150); };

  async function load(id) {
    const [job, motion] = await Promise.all([api.job(id), api.result(id)]);
    return { job, motion };
  }

  list.addEventListener('click', async (e) => {
    const id = e.target.closest('[data-open]')?.dataset.open;
    if (!id) return;
    try { onOpen(await load(id)); } catch (err) { bus.emit('error', { code: 'load', message: `could not open job ${id}: ${err.message}` }); }
  });
  list.addEventListener('change', (e) => {
    const id = e.target.dataset.pick;
    if (!id) return;
    picked = e.target.checked ? [...picked.filter((p) => p !== id), id].slice(-2) : picked.filter((p) => p !== id);
    draw();
  });
  compareBtn.addEventListener('click', async () => {
    const [a, b] = picked;
    try { onCompare(await load(a), await load(b)); } catch (err) { bus.emit('error', { code: 'load', message: `could not compare: ${err.message}` }); }
  });
  el.querySelector('[data-act=more]').addEventListener('click', () => { limit += PAGE; refresh(); });
  el.querySelector('[data-act=refresh]').addEventListener('click', refresh);

  bus.on('job', (job) => {
    if (!job.id) return; // not submitted yet, or refused: nothing on the server's list
    const known = jobs.find((j) => j.id === job.id);
    if (!known || known.status !== job.status) soon();
  });
  bus.on('job-finished', soon);
  bus.on('motion', ({ job }) => { currentId = job?.id ?? null; draw(); });
  refresh();
  return { refresh, get jobs() { return jobs; }, get picked() { return picked; } };
}

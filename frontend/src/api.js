// The server's REST + SSE API, and nothing else. Errors come back as ApiError carrying the
// HTTP status and the server's body, so the spec editor can show 422 details by field.

import { PACKED_MEDIA_TYPE, unpackMotion } from './packed.js';
import { authorization, signIn } from './signin.js';

export class ApiError extends Error {
  constructor(status, body, fallback) {
    super(describe(status, body, fallback));
    this.status = status;
    this.body = body;
  }
}

// The server's own sentence when it gave one, otherwise a plain one.
function describe(status, body, fallback) {
  if (body && typeof body.message === 'string') return body.message;
  if (body && typeof body.detail === 'string') return body.detail;
  if (body && Array.isArray(body.detail)) return body.detail.map((d) => `${d.field ?? (d.loc ?? []).join('.')}: ${d.msg}`).join('; ');
  return `${fallback} (HTTP ${status})`;
}

// One request with the signed-in key (signin.js); a 401 asks the person for a key and sends it again
// with the new one, until they give up (then the 401 is what the caller sees).
async function send(method, url, body) {
  for (;;) {
    let res;
    try {
      res = await fetch(url, {
        method,
        headers: { ...authorization(), ...(body === undefined ? {} : { 'Content-Type': 'application/json' }) },
        body: body === undefined ? undefined : JSON.stringify(body),
      });
    } catch (err) {
      throw new ApiError(0, null, `cannot reach the server at ${url}: ${err.message}`);
    }
    if (res.status !== 401) return res;
    const why = await res.clone().json().then((b) => b?.detail ?? '', () => '');
    if (!(await signIn(why))) return res;
  }
}

async function failure(res, method, url) {
  const text = await res.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch { data = { message: text }; }
  return new ApiError(res.status, data, `${method} ${url} failed`);
}

// A job's Motion: packed when the server offers it (format=packed), JSON otherwise (a server
// without the packed route ignores the parameter and answers JSON). /?format=json asks for JSON.
const FORMAT = typeof location !== 'undefined' && new URLSearchParams(location.search).get('format') === 'json' ? 'json' : 'packed';
async function motion(id) {
  const url = `/api/jobs/${encodeURIComponent(id)}/result?format=${FORMAT}`;
  const res = await send('GET', url);
  if (!res.ok) throw await failure(res, 'GET', url);
  if ((res.headers.get('Content-Type') ?? '').startsWith(PACKED_MEDIA_TYPE)) return unpackMotion(await res.arrayBuffer());
  return JSON.parse(await res.text());
}

// The list of models, as [{name, description}], whatever shape the server lists them in; null
// when this server has no /api/models.
async function models() {
  const res = await send('GET', '/api/models');
  if (res.status === 404 || res.status === 405) return null;
  if (!res.ok) throw await failure(res, 'GET', '/api/models');
  const body = await res.json();
  const list = Array.isArray(body) ? body : body?.data ?? body?.models ?? [];
  return list.map((m) => (typeof m === 'string' ? { name: m, description: '' } : { ...m, name: m.name, description: m.description ?? '' }));
}

async function request(method, url, body) {
  const res = await send(method, url, body);
  const text = await res.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch { data = { message: text }; }
  if (!res.ok) throw new ApiError(res.status, data, `${method} ${url} failed`);
  return data;
}

export const api = {
  health: () => request('GET', '/api/health'),
  submit: (spec) => request('POST', '/api/jobs', spec),
  job: (id) => request('GET', `/api/jobs/${encodeURIComponent(id)}`),
  jobs: (offset = 0, limit = 20) => request('GET', `/api/jobs?offset=${offset}&limit=${limit}`),
  result: motion,
  // The stored JSON text of a result, exactly as the server keeps it (for exporting).
  resultText: async (id) => {
    const url = `/api/jobs/${encodeURIComponent(id)}/result`;
    const res = await send('GET', url);
    if (!res.ok) throw await failure(res, 'GET', url);
    return res.text();
  },
  // A result written by the server in an export format (glb, gltf, bvh, csv: motion/export), as a Blob.
  resultFile: async (id, format) => {
    const url = `/api/jobs/${encodeURIComponent(id)}/result?format=${encodeURIComponent(format)}`;
    const res = await send('GET', url);
    if (!res.ok) throw await failure(res, 'GET', url);
    return res.blob();
  },
  tasks: () => request('GET', '/api/tasks'),
  models,
  model: (name) => request('GET', `/api/models/${encodeURIComponent(name)}`),
  coordinates: (name) => request('GET', `/api/models/${encodeURIComponent(name)}/coordinates`),
  graphs: () => request('GET', '/api/graphs'),
  cancel: (id) => request('POST', `/api/jobs/${encodeURIComponent(id)}/cancel`),

  // Follows a job's events: onProgress(progress) per `progress` event, onIterate(iterate) per
  // `iterate` event (a spacetime solver's current motion, every few iterations), onJob(job) for a
  // `job` event (its status changed: queued, running) or a status event of a job still going,
  // then onStatus(job) once it has finished. If the stream breaks before the status event, falls back to polling the job so a
  // proxy that drops SSE does not leave the page waiting. Returns stop().
  follow(id, { onProgress, onStatus, onJob = () => {}, onIterate = () => {} }) {
    let stopped = false;
    let timer = null;
    const reader = new AbortController();
    const finish = (job) => {
      if (stopped) return;
      stop();
      onStatus(job);
    };
    const poll = async () => {
      if (stopped) return;
      try {
        const job = await api.job(id);
        if (isFinished(job.status)) return finish(job);
        onJob(job);
      } catch { /* keep polling: the server may be restarting */ }
      timer = setTimeout(poll, 500);
    };
    const handlers = {
      progress: (data) => onProgress(data),
      iterate: (data) => onIterate(data),
      job: (data) => onJob(data), // queued -> running
      status: (data) => (isFinished(data.status) ? finish(data) : onJob(data)),
    };
    // The stream read with fetch, not EventSource: EventSource cannot send the API key's header.
    // If it breaks before the status event, polling takes over (simpler to reason about than a replay).
    readEvents(`/api/jobs/${encodeURIComponent(id)}/events`, reader.signal, (kind, data) => {
      if (!stopped && handlers[kind]) handlers[kind](data);
    }).catch(() => {}).finally(() => { if (!stopped && timer === null) poll(); });
    function stop() {
      stopped = true;
      reader.abort();
      if (timer !== null) clearTimeout(timer);
    }
    return stop;
  },
};

// Server-sent events over fetch: calls onEvent(kind, data) per event until the stream ends.
async function readEvents(url, signal, onEvent) {
  const res = await fetch(url, { headers: { ...authorization(), Accept: 'text/event-stream' }, signal });
  if (!res.ok || !res.body) throw new ApiError(res.status, null, `GET ${url} failed`);
  const stream = res.body.getReader();
  const decoder = new TextDecoder();
  let buffer = '';
  for (;;) {
    const { done, value } = await stream.read();
    if (done) return;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf('\n\n')) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      const event = parseEvent(block);
      if (event) onEvent(event.kind, event.data);
    }
  }
}

// One event block ("event: k\ndata: {...}"; comments start with ':'), or null for a keep-alive.
export function parseEvent(block) {
  let kind = 'message';
  const data = [];
  for (const line of block.split('\n')) {
    if (line.startsWith('event:')) kind = line.slice(6).trim();
    else if (line.startsWith('data:')) data.push(line.slice(5).replace(/^ /, ''));
  }
  return data.length ? { kind, data: JSON.parse(data.join('\n')) } : null;
}

export const FINISHED = ['succeeded', 'infeasible', 'failed', 'cancelled'];
export const isFinished = (status) => FINISHED.includes(status);
// Statuses whose result is a playable Motion (infeasible returns its last iterate).
export const hasResult = (status) => status === 'succeeded' || status === 'infeasible';

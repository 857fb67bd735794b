// The spec form's coordinate maps (q0, v0, a pose constraint's q and v): one row per coordinate
// of the model, a number field and a slider over the joint's range with its unit. A slider shows
// its value in the field while it moves and commits once, on release (its `change`); a cleared
// field removes the coordinate (the model's default, shown as the placeholder, applies).

import { guessedRow, mapRows, setCoordinate } from './coordfields.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const fieldId = (path) => `field-${path.replace(/[^A-Za-z0-9_-]/g, '_')}`;

// The rows of the map at `path`: the coordinates the model declares (doc: GET /api/models/{name}/coordinates, or null),
// else the names the value sets (a list's places when it is a list).
export function rowsFor(node, value, doc) {
  if (doc || !Array.isArray(value)) return mapRows(doc, value, { rate: node.rate });
  return value.map((v, i) => ({ ...guessedRow(String(i), { rate: node.rate }), value: typeof v === 'number' ? v : undefined }));
}

export function coordsHtml(node, path, value, doc, { modelName, titled = true }) {
  const rows = rowsFor(node, value, doc);
  const units = [...new Set(rows.map((r) => r.unit).filter(Boolean))].join(', ');
  const where = doc ? `of ${esc(modelName)}` : modelName ? `(loading ${esc(modelName)})` : '';
  const lines = rows.map((r, i) => {
    const p = `${path}.${r.name}`;
    const shown = r.value === undefined ? '' : String(r.value);
    const slider = r.value === undefined ? r.neutral : Math.min(r.max, Math.max(r.min, r.value));
    return `<div class="field coord-row" data-field="${esc(p)}" data-type="coord">
      <label for="${fieldId(p)}" title="${esc(r.guessed ? 'not a coordinate of the model' : `${r.min} to ${r.max} ${r.unit}`)}">${esc(r.name)}${r.unit ? ` <span class="unit">${esc(r.unit)}</span>` : ''}</label>
      <div class="field-input">
        <input type="text" class="coord-value" id="${fieldId(p)}" data-coord="${esc(path)}" data-index="${i}" aria-label="${esc(p)}" inputmode="decimal" autocomplete="off" placeholder="${esc(r.neutral)}" value="${esc(shown)}">
        <input type="range" class="coord-slider" data-coord-slider="${esc(path)}" data-index="${i}" aria-label="${esc(p)} slider" min="${r.min}" max="${r.max}" step="${r.step}" value="${slider}">
      </div>
      <div class="field-error" role="alert" hidden></div>
    </div>`;
  }).join('');
  const add = doc ? '' : `<div class="row add-row"><input type="text" class="new-key" data-new-coord="${esc(path)}" placeholder="coordinate name" aria-label="new coordinate of ${esc(path)}">
    <button type="button" data-add-coord="${esc(path)}">add</button></div>`;
  const empty = rows.length === 0 && doc ? '<div class="muted">this model has no coordinates</div>' : '';
  const title = titled ? `<span class="group-title" title="${esc(node.description)}">${esc(node.label)}</span> ` : '';
  return { rows, html: `${title}<span class="unit">${esc(units)} ${where}</span>${lines}${empty}${add}` };
}

// Wires the coordinate rows of form element `el`. rowsAt(path) -> the rows last drawn there;
// valueOf(path), nodeOf(path) read the spec and the form model; commit(path, value, label).
export function wireCoords(el, { rowsAt, valueOf, nodeOf, commit, setError }) {
  el.addEventListener('input', (e) => {
    const t = e.target;
    if (t.dataset.coordSlider === undefined) return;
    // While it moves the slider only previews its value in the field; its release commits.
    const field = el.querySelector(`[data-coord="${CSS.escape(t.dataset.coordSlider)}"][data-index="${t.dataset.index}"]`);
    if (field) field.value = t.value;
  });
  el.addEventListener('change', (e) => {
    const t = e.target;
    const path = t.dataset.coordSlider ?? t.dataset.coord;
    if (path === undefined) return;
    e.stopImmediatePropagation(); // not a field of its own for the form's generic handler
    const index = Number(t.dataset.index);
    const rows = rowsAt(path);
    const row = rows?.[index];
    if (!row) return;
    const text = t.value.trim();
    const v = text === '' ? null : Number(text);
    if (v !== null && !Number.isFinite(v)) { setError(`${path}.${row.name}`, `"${text}" is not a number`); return; }
    const node = nodeOf(path);
    const before = valueOf(path);
    const after = setCoordinate(before, rows, index, v, { nullable: node?.nullable });
    if (JSON.stringify(after) === JSON.stringify(before ?? null)) { setError(`${path}.${row.name}`, null); return; }
    commit(path, after, v === null ? `clear ${path}.${row.name}` : `set ${path}.${row.name}`);
  }, true);
  el.addEventListener('click', (e) => {
    const b = e.target.closest('button[data-add-coord]');
    if (!b) return;
    const path = b.dataset.addCoord;
    const name = el.querySelector(`[data-new-coord="${CSS.escape(path)}"]`).value.trim();
    if (!name) return;
    const before = valueOf(path);
    if (Array.isArray(before)) return; // a list has no names to add
    commit(path, { ...(before ?? {}), [name]: 0 }, `add ${path}.${name}`);
  });
}

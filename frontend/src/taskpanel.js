// The task panel: which kind of task and which model (from the server's lists), and the spec,
// edited as a form generated from the kind's schema or as raw JSON. It shows the current spec
// and hands every edit to its callers; it keeps no spec of its own.

import { createSpecForm } from './form.js';
import { createSpecEditor } from './spec.js';
import { presetModel } from './coordfields.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

// A spec field the model picker fills, if the kind has one: "model" given as a name (a string,
// or a string among other shapes such as an inline model).
export function modelField(schema) {
  const s = schema?.properties?.model;
  if (!s) return null;
  const branches = [s, ...(s.anyOf ?? []), ...(s.oneOf ?? [])];
  return branches.some((b) => b.type === 'string' || Array.isArray(b.enum)) ? 'model' : null;
}

// loadCoordinates(name) -> Promise of GET /api/models/{name}/coordinates; loadPresets() -> Promise of GET /api/graphs
// (the form's coordinate rows and a control graph's preset need them; both optional).
export function createTaskPanel(el, { onKind, onModel, onEdit, onSolve, defaultSpec, loadCoordinates = null, loadPresets = null }) {
  el.innerHTML = `
    <div class="panel-title">Task</div>
    <div class="picker-row">
      <label>kind <select class="kind-select" aria-label="task kind"></select></label>
      <label class="model-label">model <select class="model-select" aria-label="model"></select></label>
    </div>
    <div class="kind-description muted"></div>
    <div class="model-note muted" hidden></div>
    <div class="field-error model-error" role="alert" hidden></div>
    <div class="tabs" role="tablist">
      <button role="tab" data-tab="form" aria-selected="true">Form</button>
      <button role="tab" data-tab="json" aria-selected="false">JSON</button>
    </div>
    <div class="tab-form"></div>
    <div class="tab-json" hidden></div>`;
  const $ = (s) => el.querySelector(s);
  const kindSelect = $('.kind-select');
  const modelSelect = $('.model-select');
  const declaredCoordinates = new Map(); // name -> its declared coordinates, null while they load or when it cannot be had
  let presets = [];
  const form = createSpecForm($('.tab-form'), {
    onEdit,
    resources: {
      coordinatesOf(name) {
        // Only models the server lists are asked for (an inline or mistyped name provokes no 404).
        if (!declaredCoordinates.has(name) && loadCoordinates && models?.some((m) => m.name === name)) {
          declaredCoordinates.set(name, null);
          loadCoordinates(name).then((doc) => { declaredCoordinates.set(name, doc); form.refresh(); }, () => {});
        }
        return declaredCoordinates.get(name) ?? undefined;
      },
      models: () => (models ?? []).map((m) => m.name),
      presets: () => presets,
    },
  });
  if (loadPresets) loadPresets().then((list) => { presets = Array.isArray(list) ? list : []; form.refresh(); drawModels(); }, () => {});
  const editor = createSpecEditor($('.tab-json'), { onSolve, defaultSpec });
  let tasks = [];
  let models = null;    // null: this server lists no models
  let spec = null;
  let tab = 'form';

  function schemaOf(kind) { return tasks.find((t) => t.kind === kind)?.spec_schema ?? null; }

  function drawModels() {
    const field = spec && modelField(schemaOf(spec.kind));
    $('.model-label').hidden = !field;
    const note = $('.model-note');
    if (!field) { note.hidden = true; return; }
    const value = typeof spec[field] === 'string' ? spec[field] : null;
    // No model of its own: a control graph's preset brings its model, which is the one it runs.
    const fromPreset = value === null && !spec[field] ? presetModel(spec, presets) : null;
    const schema = schemaOf(spec.kind).properties[field];
    const fromSchema = [schema, ...(schema.anyOf ?? [])].find((b) => Array.isArray(b.enum))?.enum ?? [];
    const names = models ? models.map((m) => m.name) : fromSchema;
    const all = value && !names.includes(value) ? [...names, value] : names;
    modelSelect.innerHTML = all.map((n) => `<option value="${esc(n)}" ${n === value ? 'selected' : ''}>${esc(n)}</option>`).join('')
      + (fromPreset ? `<option value="" selected>${esc(fromPreset)} (the preset's)</option>`
        : value === null ? `<option value="" selected>${spec[field] ? '(inline model)' : '(default)'}</option>` : '');
    note.hidden = models !== null;
    note.textContent = models === null ? 'This server lists no models (GET /api/models); type a model name in the JSON if it is not here.' : '';
  }

  function drawKinds() {
    kindSelect.innerHTML = tasks.map((t) => `<option value="${esc(t.kind)}">${esc(t.title || t.kind)}</option>`).join('');
    if (spec && !tasks.some((t) => t.kind === spec.kind)) kindSelect.insertAdjacentHTML('beforeend', `<option value="${esc(spec.kind)}">${esc(spec.kind)} (not on this server)</option>`);
    if (spec) kindSelect.value = spec.kind;
  }

  function setTab(name) {
    tab = name;
    for (const b of el.querySelectorAll('[role=tab]')) b.setAttribute('aria-selected', String(b.dataset.tab === name));
    $('.tab-form').hidden = name !== 'form';
    $('.tab-json').hidden = name !== 'json';
  }

  kindSelect.addEventListener('change', () => onKind(kindSelect.value));
  modelSelect.addEventListener('change', () => { if (modelSelect.value) onModel(modelSelect.value); });
  for (const b of el.querySelectorAll('[role=tab]')) b.addEventListener('click', () => setTab(b.dataset.tab));

  return {
    form, editor,
    setTasks(list) { tasks = list ?? []; drawKinds(); },
    setModels(list) { models = list; drawModels(); },
    setSpec(s, formModel) {
      const kindChanged = spec?.kind !== s.kind;
      spec = s;
      // A spacetime spec's window is the timeline's selection (spacewindow.js), not a form field.
      if (kindChanged || formModel !== form.model) form.setModel(formModel, [modelField(schemaOf(s.kind)), s.kind === 'spacetime' && 'window']);
      form.setSpec(s);
      editor.setSpec(s);
      drawKinds();
      drawModels();
      $('.kind-description').textContent = tasks.find((t) => t.kind === s.kind)?.description ?? '';
    },
    // The server's 422: each message beside its field; the model's beside the model picker.
    showErrors(e) {
      const detail = e?.detail ?? (e ? [{ loc: [], msg: e.message }] : null);
      const field = spec && modelField(schemaOf(spec.kind));
      const isModel = (d) => field && String((d.loc ?? [])[0] ?? d.field ?? '') === field;
      const box = $('.model-error');
      const mine = (detail ?? []).filter(isModel);
      box.hidden = mine.length === 0;
      box.textContent = mine.map((d) => d.msg).join('; ');
      form.showErrors(detail && detail.filter((d) => !isModel(d)));
      editor.showErrors(e);
    },
    setTab,
    get tab() { return tab; },
  };
}

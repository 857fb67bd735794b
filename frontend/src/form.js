// The spec as a form, generated from the kind's JSON schema (schemaform.js). Every committed
// field change is handed to `onEdit({path: value}, label)`, which makes it one undoable command;
// the form itself never keeps a spec of its own: setSpec() redraws it from the current one.
// The server's 422 details appear in words under the field they name. Coordinate maps are rows
// of the spec's model (formcoords.js); lists of objects are collapsible items with a shape picker
// for a union; a model is picked by name; a control graph's preset is shown by its name.

import { childNode, defaultValue, isNumberList, isNumeric, parseField, placeErrors, variantOf } from './schemaform.js';
import { coordsHtml, wireCoords } from './formcoords.js';
import { itemSummary, newItem } from './formitems.js';
import { modelNameFor } from './coordfields.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const join = (path, key) => (path === '' ? String(key) : `${path}.${key}`);
const fieldId = (path) => `field-${path.replace(/[^A-Za-z0-9_-]/g, '_')}`;

function boundsText(n) {
  const lo = n.min === undefined ? '' : `${n.minExclusive ? '>' : '≥'} ${n.min}`;
  const hi = n.max === undefined ? '' : `${n.maxExclusive ? '<' : '≤'} ${n.max}`;
  return [lo, hi].filter(Boolean).join(', ');
}

const show = (v) => (v === null || v === undefined ? '' : String(v));

// resources: {coordinatesOf(name) -> the coordinates the server declares for a model, or undefined (asked for, then refresh()), models()
// -> names the server lists, presets() -> [{name, model}] of control-graph presets}.
export function createSpecForm(el, { onEdit, resources = {} }) {
  const coordinatesOf = resources.coordinatesOf ?? (() => undefined);
  const modelNames = resources.models ?? (() => []);
  const presets = resources.presets ?? (() => []);
  el.classList.add('spec-form');
  let model = null;
  let skip = new Set(); // top-level fields other controls edit (the model picker's "model", the timeline's "window")
  let spec = {};
  let serverErrors = null;
  const localErrors = new Map(); // path -> message for text that could not be read at all
  const coordRows = new Map();   // coordinate map path -> the rows drawn for it
  const collapsed = new Set();   // list item paths folded shut, kept across redraws

  function leafInput(node, path, value) {
    const id = fieldId(path);
    const common = `id="${id}" data-path="${esc(path)}" aria-label="${esc(path)}"`;
    switch (node.type) {
      case 'boolean':
        return `<input type="checkbox" ${common} ${value ? 'checked' : ''}>`;
      case 'enum':
        return `<select ${common}>${node.options.map((o) => `<option value="${esc(JSON.stringify(o))}" ${o === value ? 'selected' : ''}>${esc(o)}</option>`).join('')}</select>`;
      case 'const':
        return `<input type="text" ${common} value="${esc(value ?? node.value)}" readonly>`;
      case 'json':
        return `<textarea ${common} rows="2" spellcheck="false">${esc(value === undefined ? '' : JSON.stringify(value))}</textarea>`;
      default: {
        const text = isNumberList(node) ? (value ?? []).join(', ') : show(value);
        const mode = isNumeric(node) ? 'inputmode="decimal"' : '';
        // a field the spec leaves out shows the default that then applies (inside a group given only in part, too)
        const fallback = value === undefined && node.hasDefault && node.default != null
          ? (Array.isArray(node.default) ? node.default.join(', ') : show(node.default)) : '';
        const placeholder = fallback ? `placeholder="${esc(fallback)}"` : node.nullable ? 'placeholder="none"'
          : node.type === 'numtext' ? 'placeholder="a number or a name"' : '';
        return `<input type="text" ${common} ${mode} ${placeholder} value="${esc(text)}" autocomplete="off">`;
      }
    }
  }

  function row(node, path, value, inner) {
    const unit = node.unit ? ` <span class="unit">${esc(node.unit)}</span>` : '';
    const hint = isNumeric(node) ? boundsText(node) : isNumberList(node) ? 'numbers, comma separated' : '';
    return `<div class="field" data-field="${esc(path)}" data-type="${node.type}">
      <label for="${fieldId(path)}" title="${esc(node.description)}">${esc(node.label)}${unit}</label>
      <div class="field-input">${inner ?? leafInput(node, path, value)}${hint ? `<span class="bounds">${esc(hint)}</span>` : ''}</div>
      <div class="field-error" role="alert" hidden></div>
    </div>`;
  }

  // A nullable group (an optional nested object, an optional list) is switched on and off.
  function toggle(node, path, value) {
    return `<label class="null-toggle"><input type="checkbox" data-toggle="${esc(path)}" ${value === null || value === undefined ? '' : 'checked'}> ${esc(node.label)}</label>`;
  }

  function group(node, path, value) {
    const off = value === null || value === undefined;
    if (node.type === 'coords' && !off) return coordsGroup(node, path, value);
    if (node.type === 'object' && typeof value === 'string') return presetRow(node, path, value);
    const head = node.nullable ? toggle(node, path, value) : `<span class="group-title" title="${esc(node.description)}">${esc(node.label)}</span>`;
    let body = '';
    if (!off) {
      if (node.type === 'object') body = objectFields(node, path, value);
      else if (node.type === 'variant') body = variantFields(node, path, value);
      else body = arrayItems(node, path, value);
    }
    return `<fieldset class="group" data-field="${esc(path)}" data-type="${node.type}"><legend>${head}</legend>${body}
      <div class="field-error" role="alert" hidden></div></fieldset>`;
  }

  function objectFields(node, path, value) {
    const known = new Set(node.fields.map((f) => f.key));
    const hidden = (f) => path === '' && (f.type === 'const' || skip.has(f.key));
    let html = node.fields.filter((f) => !hidden(f)).map((f) => render(f, join(path, f.key), value?.[f.key])).join('');
    if (node.values) {
      for (const [k, v] of Object.entries(value ?? {})) {
        if (!known.has(k)) html += render(childNode(node, k), join(path, k), v, true);
      }
      html += `<div class="row add-row"><input type="text" class="new-key" data-new-key="${esc(path)}" placeholder="new ${esc(node.values.label === '*' ? 'key' : node.values.label)}" aria-label="new key of ${esc(path)}">
        <button type="button" data-add-key="${esc(path)}">add</button></div>`;
    }
    return html;
  }

  function arrayItems(node, path, value) {
    const items = Array.isArray(value) ? value : [];
    if (node.prefix) return `<div class="tuple">${node.prefix.map((p, i) => leafOrGroup(p, join(path, i), items[i])).join('')}</div>`;
    const canRemove = items.length > node.minItems;
    const isGroup = (n) => n.type === 'object' || n.type === 'variant';
    let html = items.map((v, i) => {
      const p = join(path, i);
      const child = childNode(node, i, v);
      const remove = canRemove ? `<button type="button" class="link" data-remove="${esc(path)}" data-index="${i}" aria-label="remove item ${i + 1} of ${esc(path)}">remove</button>` : '';
      if (!isGroup(child)) return `<div class="item"><div class="item-head"><span>${i + 1}</span>${remove}</div>${render(child, p, v)}</div>`;
      // An object item folds to one line (what it is and its name), so a long list stays readable.
      return `<details class="item" data-item="${esc(p)}" ${collapsed.has(p) ? '' : 'open'}><summary class="item-head"><span>${i + 1}</span>
        <span class="item-summary">${esc(itemSummary(child, v))}</span>${remove}</summary>${render(child, p, v)}</details>`;
    }).join('');
    if (items.length < node.maxItems) {
      const pick = node.items.type === 'variant'
        ? `<select data-add-type="${esc(path)}" aria-label="type of the new item of ${esc(path)}">${node.items.variants.map((v) => `<option value="${esc(v.value)}">${esc(v.value)}</option>`).join('')}</select>` : '';
      html += `<div class="row add-row">${pick}<button type="button" data-add-item="${esc(path)}">add ${esc(node.label)}</button></div>`;
    }
    return html;
  }

  // A union of object shapes: which one (its tag) and that shape's fields.
  function variantFields(node, path, value) {
    const v = variantOf(node, value);
    const options = node.variants.map((x) => `<option value="${esc(JSON.stringify(x.value))}" ${x === v ? 'selected' : ''}>${esc(x.value)}</option>`).join('');
    const tagPath = join(path, node.tag);
    const pick = `<div class="field" data-field="${esc(tagPath)}" data-type="variant"><label for="${fieldId(tagPath)}">${esc(node.tag)}</label>
      <div class="field-input"><select id="${fieldId(tagPath)}" data-variant="${esc(path)}" aria-label="${esc(tagPath)}">${options}</select></div><div class="field-error" role="alert" hidden></div></div>`;
    const fields = { ...v.node, fields: v.node.fields.filter((f) => f.key !== node.tag) };
    return pick + objectFields(fields, path, value);
  }

  function coordsGroup(node, path, value) {
    const name = modelNameFor(spec, path, presets());
    const doc = name ? coordinatesOf(name) ?? null : null;
    const { rows, html } = coordsHtml(node, path, value, doc, { modelName: name, titled: !node.nullable });
    coordRows.set(path, rows);
    const head = node.nullable ? `<legend>${toggle(node, path, value)}</legend>` : '';
    return `<fieldset class="group coords" data-field="${esc(path)}" data-type="coords">${head}${html}<div class="field-error" role="alert" hidden></div></fieldset>`;
  }

  // An object given by a name (a control graph's preset): the name, picked among the presets.
  function presetRow(node, path, value) {
    const names = presets().map((p) => p.name);
    const all = names.includes(value) ? names : [value, ...names];
    const input = `<select id="${fieldId(path)}" data-preset="${esc(path)}" aria-label="${esc(path)} preset">${all.map((n) => `<option value="${esc(n)}" ${n === value ? 'selected' : ''}>${esc(n)}</option>`).join('')}</select>`;
    return `${row({ ...node, label: `${node.label} (preset)` }, path, value, input)}`;
  }

  // A model by name (a select of the server's models) or inline (JSON text).
  function modelRow(node, path, value) {
    const names = modelNames();
    if (typeof value === 'object' && value !== null) return row({ ...node, type: 'json', label: `${node.label} (inline)` }, path, value);
    if (!names.length) return row({ ...node, type: 'string' }, path, value);
    const all = value && !names.includes(value) ? [value, ...names] : names;
    const input = `<select id="${fieldId(path)}" data-model-name="${esc(path)}" aria-label="${esc(path)}">${value ? '' : '<option value="" selected>(pick a model)</option>'}${all.map((n) => `<option value="${esc(n)}" ${n === value ? 'selected' : ''}>${esc(n)}</option>`).join('')}</select>`;
    return row(node, path, value, input);
  }

  function leafOrGroup(node, path, value) {
    if (node.type === 'modelref') return modelRow(node, path, value);
    // A map the spec leaves out is still its model's rows (their defaults as placeholders).
    if (node.type === 'coords') return value == null && node.nullable ? group(node, path, value) : coordsGroup(node, path, value ?? {});
    return node.type === 'object' || node.type === 'variant' || (node.type === 'array' && !isNumberList(node)) ? group(node, path, value) : row(node, path, value);
  }

  function render(node, path, value, removable = false) {
    const html = leafOrGroup(node, path, value);
    if (!removable) return html;
    // The remove button goes in the entry's own label (a group's legend), not a field inside it.
    const button = ` <button type="button" class="link" data-remove-key="${esc(path)}">remove</button>`;
    return html.startsWith('<fieldset') ? html.replace('</legend>', `${button}</legend>`) : html.replace('</label>', `${button}</label>`);
  }

  function draw() {
    if (!model) { el.innerHTML = '<div class="muted">No schema for this kind.</div>'; return; }
    // Focus survives the redraw an edit causes (every input has a unique aria-label).
    const focused = document.activeElement?.closest?.('.spec-form') === el ? document.activeElement.getAttribute('aria-label') : null;
    coordRows.clear();
    el.innerHTML = `<div class="form-errors" role="alert" hidden></div>${objectFields(model, '', spec)}`;
    if (focused) el.querySelector(`[aria-label="${CSS.escape(focused)}"]`)?.focus();
    applyErrors();
  }

  function applyErrors() {
    if (!model) return;
    for (const box of el.querySelectorAll('.field-error')) { box.hidden = true; box.textContent = ''; }
    for (const input of el.querySelectorAll('[aria-invalid]')) input.removeAttribute('aria-invalid');
    const shown = [...el.querySelectorAll('[data-field]')].map((f) => f.dataset.field);
    const { byPath, unplaced } = placeErrors(serverErrors ?? [], shown);
    for (const [p, msg] of localErrors) byPath.set(p, [...(byPath.get(p) ?? []), msg]);
    for (const [p, msgs] of byPath) {
      const field = el.querySelector(`[data-field="${CSS.escape(p)}"]`);
      if (!field) { unplaced.push(`${p}: ${msgs.join('; ')}`); continue; }
      const box = [...field.children].find((c) => c.classList.contains('field-error'));
      box.textContent = msgs.join('; ');
      box.hidden = false;
      field.querySelector(`[data-path="${CSS.escape(p)}"]`)?.setAttribute('aria-invalid', 'true');
    }
    const top = el.querySelector('.form-errors');
    top.hidden = unplaced.length === 0;
    top.textContent = unplaced.join('; ');
  }

  const valueOf = (path) => path.split('.').reduce((v, k) => (v == null ? undefined : v[k]), spec);
  const nodeOf = (path) => {
    let node = model;
    const parts = path.split('.');
    parts.forEach((k, i) => { node = node && childNode(node, k, valueOf(parts.slice(0, i).join('.'))); });
    return node;
  };

  function commit(path, value, label = `set ${path}`) {
    localErrors.delete(path);
    onEdit({ [path]: value }, label);
  }

  wireCoords(el, {
    rowsAt: (path) => coordRows.get(path), valueOf, nodeOf, commit,
    setError(path, msg) { if (msg) localErrors.set(path, msg); else localErrors.delete(path); applyErrors(); },
  });
  el.addEventListener('toggle', (e) => {
    const p = e.target.dataset?.item;
    if (p === undefined) return;
    if (e.target.open) collapsed.delete(p); else collapsed.add(p);
  }, true);

  el.addEventListener('change', (e) => {
    const t = e.target;
    if (t.dataset.variant !== undefined) { // another shape: its defaults, keeping the item's name
      const path = t.dataset.variant;
      const node = nodeOf(path);
      const old = valueOf(path) ?? {};
      const v = node.variants.find((x) => JSON.stringify(x.value) === t.value);
      const next = defaultValue({ ...v.node, required: true });
      if (old.name && 'name' in next) next.name = old.name;
      commit(path, next, `${path} as ${v.value}`);
      return;
    }
    if (t.dataset.preset !== undefined || t.dataset.modelName !== undefined) {
      const path = t.dataset.preset ?? t.dataset.modelName;
      if (t.value && t.value !== valueOf(path)) commit(path, t.value);
      return;
    }
    if (t.dataset.toggle !== undefined) {
      const path = t.dataset.toggle;
      commit(path, t.checked ? defaultValue({ ...nodeOf(path), hasDefault: false, nullable: false }) : null, `${t.checked ? 'set' : 'clear'} ${path}`);
      return;
    }
    const path = t.dataset.path;
    if (!path || t.readOnly) return;
    const node = nodeOf(path);
    if (!node) return;
    let r;
    if (node.type === 'boolean') r = { value: t.checked };
    else if (node.type === 'enum') r = { value: JSON.parse(t.value) };
    else r = parseField(node, t.value);
    if (r.error) { localErrors.set(path, r.error); applyErrors(); return; }
    if (JSON.stringify(r.value) === JSON.stringify(valueOf(path))) { if (localErrors.delete(path)) applyErrors(); return; }
    commit(path, r.value);
  });

  el.addEventListener('click', (e) => {
    const b = e.target.closest('button');
    if (!b) return;
    if (b.dataset.addItem !== undefined) {
      const path = b.dataset.addItem;
      const node = nodeOf(path);
      const list = valueOf(path) ?? [];
      const variant = el.querySelector(`[data-add-type="${CSS.escape(path)}"]`)?.value ?? null;
      const next = newItem(node, list, { variant, models: modelNames() });
      commit(path, [...list, next], `add ${variant ?? 'item'} to ${path}`);
    } else if (b.dataset.remove !== undefined) {
      const path = b.dataset.remove;
      const list = valueOf(path) ?? [];
      commit(path, list.filter((_, i) => i !== Number(b.dataset.index)), `remove from ${path}`);
    } else if (b.dataset.addKey !== undefined) {
      const path = b.dataset.addKey;
      const key = el.querySelector(`[data-new-key="${CSS.escape(path)}"]`).value.trim();
      if (!key) return;
      const node = nodeOf(path);
      commit(join(path, key), defaultValue({ ...node.values, hasDefault: false }), `add ${join(path, key)}`);
    } else if (b.dataset.removeKey !== undefined) {
      const path = b.dataset.removeKey;
      const parent = path.split('.').slice(0, -1).join('.');
      const key = path.split('.').at(-1);
      if (!parent) return; // the spec's own fields are not removable, only a dict's entries
      const obj = { ...valueOf(parent) };
      delete obj[key];
      commit(parent, obj, `remove ${path}`);
    }
  });
  // Enter in a text field commits it (as leaving it does).
  el.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' && e.target.matches('input[type=text]')) { e.preventDefault(); e.target.dispatchEvent(new Event('change', { bubbles: true })); }
  });

  return {
    setModel(m, skipKeys = null) { model = m; skip = new Set([skipKeys].flat().filter(Boolean)); localErrors.clear(); serverErrors = null; draw(); },
    get model() { return model; },
    setSpec(s) { spec = s ?? {}; draw(); },
    // A model or the presets arrived (resources): the rows that wait for them are drawn again.
    refresh() { draw(); },
    // detail: the server's 422 list ({loc, field, msg}); null clears.
    showErrors(detail) { serverErrors = detail ?? null; if (!detail) localErrors.clear(); applyErrors(); },
    fieldError: (path) => el.querySelector(`[data-field="${CSS.escape(path)}"] > .field-error`)?.textContent ?? null,
  };
}

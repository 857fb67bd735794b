// The spec as a form, generated from the kind's JSON schema (schemaform.js). Every committed
// field change is handed to `onEdit({path: value}, label)`, which makes it one undoable command;
// the form itself never keeps a spec of its own: setSpec() redraws it from the current one.
// The server's 422 details appear in words under the field they name.

import { childNode, defaultValue, isNumberList, isNumeric, parseField, placeErrors } from './schemaform.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const join = (path, key) => (path === '' ? String(key) : `${path}.${key}`);
const fieldId = (path) => `field-${path.replace(/[^A-Za-z0-9_-]/g, '_')}`;

function boundsText(n) {
  const lo = n.min === undefined ? '' : `${n.minExclusive ? '>' : '≥'} ${n.min}`;
  const hi = n.max === undefined ? '' : `${n.maxExclusive ? '<' : '≤'} ${n.max}`;
  return [lo, hi].filter(Boolean).join(', ');
}

const show = (v) => (v === null || v === undefined ? '' : String(v));

export function createSpecForm(el, { onEdit }) {
  el.classList.add('spec-form');
  let model = null;
  let skip = new Set(); // top-level fields other controls edit (the model picker's "model", the timeline's "window")
  let spec = {};
  let serverErrors = null;
  const localErrors = new Map(); // path -> message for text that could not be read at all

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
        const placeholder = node.nullable ? 'placeholder="none"' : '';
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
    const head = node.nullable ? toggle(node, path, value) : `<span class="group-title" title="${esc(node.description)}">${esc(node.label)}</span>`;
    let body = '';
    if (!off) {
      if (node.type === 'object') body = objectFields(node, path, value);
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
    let html = items.map((v, i) => `<div class="item"><div class="item-head"><span>${i + 1}</span>${canRemove ? `<button type="button" class="link" data-remove="${esc(path)}" data-index="${i}" aria-label="remove item ${i + 1} of ${esc(path)}">remove</button>` : ''}</div>
      ${render(childNode(node, i), join(path, i), v)}</div>`).join('');
    if (items.length < node.maxItems) html += `<button type="button" data-add-item="${esc(path)}">add ${esc(node.label)}</button>`;
    return html;
  }

  function leafOrGroup(node, path, value) {
    return node.type === 'object' || (node.type === 'array' && !isNumberList(node)) ? group(node, path, value) : row(node, path, value);
  }

  function render(node, path, value, removable = false) {
    const html = leafOrGroup(node, path, value);
    return removable ? html.replace('</label>', ` <button type="button" class="link" data-remove-key="${esc(path)}">remove</button></label>`) : html;
  }

  function draw() {
    if (!model) { el.innerHTML = '<div class="muted">No schema for this kind.</div>'; return; }
    const focused = document.activeElement?.closest?.('.spec-form') === el ? document.activeElement.dataset.path : null;
    el.innerHTML = `<div class="form-errors" role="alert" hidden></div>${objectFields(model, '', spec)}`;
    if (focused) el.querySelector(`[data-path="${CSS.escape(focused)}"]`)?.focus();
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

  const nodeOf = (path) => {
    let node = model;
    for (const k of path.split('.')) node = node && childNode(node, k);
    return node;
  };
  const valueOf = (path) => path.split('.').reduce((v, k) => (v == null ? undefined : v[k]), spec);

  function commit(path, value, label = `set ${path}`) {
    localErrors.delete(path);
    onEdit({ [path]: value }, label);
  }

  el.addEventListener('change', (e) => {
    const t = e.target;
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
      const next = list.length ? structuredClone(list.at(-1)) : defaultValue({ ...node.items, hasDefault: node.items.hasDefault });
      commit(path, [...list, next], `add to ${path}`);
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
    // detail: the server's 422 list ({loc, field, msg}); null clears.
    showErrors(detail) { serverErrors = detail ?? null; if (!detail) localErrors.clear(); applyErrors(); },
    fieldError: (path) => el.querySelector(`[data-field="${CSS.escape(path)}"] > .field-error`)?.textContent ?? null,
  };
}

// Numbers the server marks for the scene (`x-scene: {widget: "slider", min, max}` on a spec field,
// models/fields.py scene_slider: the jump's base mass and torque scales): a slider each over the 3D
// view, over the range the server names (the values worth trying, inside the field's bounds). Dragging shows the value; releasing commits one command setting that field,
// and the task is solved again as after any edit. `sceneSliders` (pure) finds them in a form model.

import { getPath } from './specpath.js';

const STEPS = 200; // positions along a slider's range

// [{path, label, unit, min, max, step, default}] of the form model's number fields marked for the scene,
// through nested objects (not lists: a slider stands for one field of the spec).
export function sceneSliders(model, prefix = '') {
  const out = [];
  for (const f of model?.fields ?? []) {
    const path = prefix + f.key;
    if (f.type === 'object') out.push(...sceneSliders(f, `${path}.`));
    else if ((f.type === 'number' || f.type === 'integer') && f.scene?.widget === 'slider') {
      const min = f.scene.min ?? f.min;
      const max = f.scene.max ?? f.max;
      if (!Number.isFinite(min) || !Number.isFinite(max) || !(max > min)) continue;
      const step = f.type === 'integer' ? 1 : (max - min) / STEPS;
      out.push({ path, label: f.label, unit: f.unit, min, max, step, default: f.default });
    }
  }
  return out;
}

const round = (v) => Number(v.toPrecision(6));
const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

export function createSceneSliders(container, { onCommit }) {
  const el = document.createElement('div');
  el.className = 'scene-sliders';
  el.hidden = true;
  container.appendChild(el);
  let key = '';

  // Re-drawn when the kind's sliders change; otherwise only the values follow the spec.
  function update(spec, model) {
    const sliders = sceneSliders(model);
    const k = sliders.map((s) => s.path).join(',');
    if (k !== key) {
      key = k;
      el.innerHTML = sliders.map((s) => `<label class="scene-slider" data-path="${esc(s.path)}">
          <span class="scene-slider-name">${esc(s.label)}</span>
          <input type="range" min="${s.min}" max="${s.max}" step="${s.step}" aria-label="${esc(s.label)}">
          <output></output></label>`).join('');
      for (const s of sliders) {
        const row = el.querySelector(`[data-path="${CSS.escape(s.path)}"]`);
        const input = row.querySelector('input');
        const out = row.querySelector('output');
        input.addEventListener('input', () => { out.textContent = `${round(Number(input.value))}${s.unit ? ` ${s.unit}` : ''}`; });
        input.addEventListener('change', () => onCommit({ [s.path]: round(Number(input.value)) }, `${s.label} ${round(Number(input.value))}`));
        row.slider = s;
      }
    }
    el.hidden = sliders.length === 0;
    for (const row of el.querySelectorAll('.scene-slider')) {
      const s = row.slider;
      const v = getPath(spec, s.path) ?? s.default ?? s.min;
      row.querySelector('input').value = String(v);
      row.querySelector('output').textContent = `${round(Number(v))}${s.unit ? ` ${s.unit}` : ''}`;
    }
  }
  return { update, get element() { return el; } };
}

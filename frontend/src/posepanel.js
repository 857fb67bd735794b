// Pose a keyframe with joint sliders, where the spec has keyframe poses or pose constraints
// (poses.js; the constraints panel picks one with choose(path)). Moving a
// slider previews the pose in the scene (when the server describes the model's joints:
// kinematics.js); releasing it commits one command that sets that coordinate in the spec, and
// the task is solved again.

import { findPoses, poseCoordinates, poseValue, sliderRange } from './poses.js';
import { bodyPoses, hasKinematics } from './kinematics.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const DECIMALS = 4;

export function createPosePanel(el, { viewport, onCommit }) {
  el.hidden = true;
  let poses = [];
  let chosen = 0;
  let ctx = { spec: null, motion: null, detail: null };
  let sliding = false; // a slider held: a redraw would drop it, so it waits for the release
  let stale = false;

  function values(pose) {
    return Object.fromEntries(poseCoordinates(pose, ctx.motion).map((n) => [n, poseValue(ctx.spec, pose, n, ctx.motion)]));
  }

  function preview(pose, q) {
    if (!hasKinematics(ctx.detail) || !ctx.motion) return;
    // Coordinates the pose leaves out are the motion's at the keyframe's time.
    const base = {};
    for (const n of Object.keys(ctx.motion.coordinates ?? {})) base[n] = poseValue({}, { ...pose, path: '' }, n, ctx.motion);
    try { viewport.setPosePreview(bodyPoses(ctx.detail, { ...base, ...q })); } catch { viewport.setPosePreview(null); }
  }

  function draw() {
    el.hidden = poses.length === 0;
    if (!poses.length) { el.innerHTML = ''; viewport.setPosePreview?.(null); return; }
    chosen = Math.min(chosen, poses.length - 1);
    const pose = poses[chosen];
    const q = values(pose);
    const rows = Object.entries(q).map(([n, v]) => {
      const [lo, hi] = sliderRange(pose, n, v, ctx.detail);
      const set = pose.keys.includes(n) || pose.fixed.includes(n);
      return `<div class="pose-row${set ? ' set' : ''}" title="${set ? 'set in the spec' : 'not in the spec yet: the slider starts from the motion'}">
        <label for="pose-${esc(n)}">${esc(n)}</label>
        <input type="range" id="pose-${esc(n)}" data-coord="${esc(n)}" min="${lo}" max="${hi}" step="any" value="${v}" aria-label="${esc(n)}">
        <output>${v.toFixed(3)}</output></div>`;
    }).join('');
    el.innerHTML = `<div class="panel-title">Keyframe pose <span class="hint">slide, release to solve</span></div>
      ${poses.length > 1 ? `<select class="pose-select" aria-label="keyframe">${poses.map((p, i) => `<option value="${i}" ${i === chosen ? 'selected' : ''}>${esc(p.label)}</option>`).join('')}</select>` : `<div class="muted">${esc(pose.label)}</div>`}
      <div class="pose-sliders">${rows || '<div class="muted">No coordinates to pose yet: solve once.</div>'}</div>
      ${hasKinematics(ctx.detail) ? '' : '<div class="muted">(no preview: the server does not describe this model\'s joints)</div>'}`;
  }

  el.addEventListener('pointerdown', (e) => { if (e.target.dataset.coord) sliding = true; });
  window.addEventListener('pointerup', () => {
    if (!sliding) return;
    sliding = false;
    if (stale) { stale = false; draw(); }
  });
  el.addEventListener('input', (e) => {
    const n = e.target.dataset.coord;
    if (!n) return;
    const v = Number(e.target.value);
    e.target.nextElementSibling.textContent = v.toFixed(3);
    const pose = poses[chosen];
    preview(pose, { ...values(pose), [n]: v });
  });
  el.addEventListener('change', (e) => {
    if (e.target.matches('.pose-select')) { chosen = Number(e.target.value); viewport.setPosePreview?.(null); draw(); return; }
    const n = e.target.dataset.coord;
    if (!n) return;
    const pose = poses[chosen];
    viewport.setPosePreview?.(null);
    onCommit({ [`${pose.path}.${n}`]: Number(Number(e.target.value).toFixed(DECIMALS)) }, `pose ${n}`);
  });

  return {
    // model: the kind's form model; spec: the current spec; motion: the current motion
    set(model, spec, motion, detail) {
      ctx = { spec, motion, detail };
      poses = findPoses(model, spec);
      if (sliding) stale = true; else draw();
    },
    // Show the sliders of the pose at this spec path (a pose constraint's "constraints.2.q").
    choose(path) {
      const i = poses.findIndex((p) => p.path === path);
      if (i < 0 || i === chosen) return i >= 0;
      chosen = i;
      viewport.setPosePreview?.(null);
      if (!sliding) draw();
      return true;
    },
    get poses() { return poses; },
    get chosen() { return poses[chosen]?.path ?? null; },
  };
}

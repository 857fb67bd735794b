// The constraints panel (Task tab), for a spec with a `constraints` list (the spacetime kind):
// every constraint listed with its name, type, time and what the last solve missed of it (in
// red, in the server's words); a click selects one (its handle selected, its pose's sliders
// shown, its obstacle lit, the playhead at its time); × removes it; and new ones are placed at
// the playhead: a pose (the figure's pose there, then adjusted with the pose sliders), a point
// target (click a body: the point clicked, held where it is now; drag its handle after the
// solve), an obstacle box (click the floor). Each change is one command replacing the list, so
// undo and redo work and the spec re-solves as every edit does. What is built is pure
// (constraintedit.js); obstacles are drawn here, as boxes on the floor.

import * as THREE from 'three';
import { verdict } from './jobs.js';
import { VIOLATION_COLOR } from './checks.js';
import {
  constraintRows, constraintSchema, handleName, obstacleBoxes, obstacleConstraint, offers, pointConstraint,
  poseConstraint, withConstraint, withoutConstraint,
} from './constraintedit.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const OBSTACLE_DEPTH = 0.4; // m across the floor (the constraint holds along x only)
const PICKS = {
  point: 'Click a body in the scene: the point clicked is held where it is now, at the playhead.',
  obstacle: 'Click the floor where the obstacle goes.',
};

export function createConstraintPanel(el, { bus, viewport, handles, poses, getSpec, getMotion, getTime, formOf, commit, seek, pause }) {
  el.hidden = true;
  let selected = null;     // the selected constraint's name (survives edits that move it in the list)
  let mode = null;         // 'point' | 'obstacle' while the next click in the scene places one
  let answered = null;     // the spec the motion on screen answers
  let message = '';        // a refusal to say (no body there, not solved yet)

  const root = new THREE.Group();
  root.name = 'obstacles';
  viewport.scene.add(root);

  const schemaNow = () => constraintSchema(formOf(getSpec().kind));
  const motionOfSpec = () => { const m = getMotion(); return m && m.kind === getSpec().kind ? m : null; };

  function drawObstacles(rows) {
    for (const o of [...root.children]) { root.remove(o); o.geometry.dispose(); o.material.dispose(); }
    for (const b of obstacleBoxes(getSpec())) {
      const row = rows[b.index];
      const color = row?.violated ? VIOLATION_COLOR : row?.name === selected ? '#ffd166' : '#b08968';
      const box = new THREE.Mesh(new THREE.BoxGeometry(b.x_max - b.x_min, Math.max(b.height, 1e-3), OBSTACLE_DEPTH),
        new THREE.MeshStandardMaterial({ color, transparent: true, opacity: 0.75, roughness: 0.8 }));
      box.position.set((b.x_min + b.x_max) / 2, Math.max(b.height, 1e-3) / 2, 0);
      box.name = `obstacle_${b.index}`;
      box.userData.constraint = b.index;
      root.add(box);
    }
    viewport.requestRender();
  }

  function draw() {
    const schema = schemaNow();
    const spec = getSpec();
    el.hidden = !schema;
    if (!schema) { el.innerHTML = ''; drawObstacles([]); return; }
    const motion = motionOfSpec();
    const fresh = motion && answered === spec;
    const rows = constraintRows(spec, fresh ? motion : { times: motion?.times });
    const can = (type, keys) => offers(schema, type, keys);
    const button = (type, keys, text, title) => (can(type, keys)
      ? `<button data-add="${type}" ${motion ? '' : 'disabled'} class="${mode === type ? 'active' : ''}" title="${esc(title)}">${text}</button>` : '');
    const status = fresh && motion.solver?.status && motion.solver.status !== 'succeeded' ? verdict(motion) : '';
    const list = rows.map((r) => `<li class="constraint-row${r.name === selected ? ' selected' : ''}${r.violated ? ' c-violated' : ''}" data-index="${r.index}" role="option" aria-selected="${r.name === selected}" title="${esc(r.missed || 'click to select')}">
        <span class="c-name">${esc(r.name)}</span><span class="c-type">${esc(r.type)}</span>
        <span class="c-time">${r.time == null ? (r.at == null ? 'all times' : esc(r.at)) : `t = ${r.time.toFixed(3)} s`}</span>
        <button class="c-remove" data-remove="${r.index}" aria-label="remove ${esc(r.name)}" title="remove (undo: Ctrl+Z)">×</button>
        ${fresh ? `<span class="c-state">${r.missed ? esc(r.missed) : 'met'}</span>` : ''}</li>`).join('');
    el.innerHTML = `<div class="panel-title">Constraints <span class="hint">${fresh || !motion ? 'click one to select' : 'solving the edit…'}</span></div>
      <div class="constraint-tools">
        ${button('pose', ['at', 'q'], '+ pose', 'a pose constraint at the playhead: the figure\'s pose there, then adjusted with the pose sliders')}
        ${button('point', ['body', 'point', 'at', 'position'], '+ point target', 'click a body: that point held where it is at the playhead (drag its handle after the solve)')}
        ${button('obstacle', ['x_min', 'x_max', 'height'], '+ obstacle', 'click the floor: a box the contact points pass over')}
      </div>
      ${mode ? `<div class="constraint-pick">${esc(PICKS[mode])} <button data-act="cancel">cancel</button></div>` : ''}
      ${message ? `<div class="constraint-message">${esc(message)}</div>` : ''}
      ${status ? `<div class="constraint-verdict">${esc(status)}</div>` : ''}
      <ul class="constraint-list${fresh ? '' : ' pending'}" role="listbox" aria-label="constraints">${list || '<li class="muted">No constraints.</li>'}</ul>`;
    drawObstacles(rows); // from the spec at once (red only once a motion answers it)
  }

  function edit(constraints, label, select = undefined) {
    if (select !== undefined) selected = select;
    message = '';
    commit(constraints, label);
  }

  // Selecting: the row lit, the playhead at its time, its handle or pose sliders brought up.
  function select(index) {
    const spec = getSpec();
    const c = spec.constraints?.[index];
    if (!c) return;
    const row = constraintRows(spec, motionOfSpec())[index];
    selected = row.name;
    if (row.time != null && motionOfSpec()) seek(row.time);
    if (c.type === 'point' || c.type === 'com') handles.select(handleName(c, index));
    if (c.type === 'pose') poses.choose(`constraints.${index}.q`);
    draw();
  }

  function add(type) {
    const schema = schemaNow();
    const motion = motionOfSpec();
    if (!schema || !motion) return;
    if (type === 'pose') {
      const spec = getSpec();
      let c;
      try { c = poseConstraint(schema, { spec, motion, time: getTime() }); } catch (err) { message = err.message; draw(); return; }
      edit(withConstraint(spec.constraints, c), `add ${c.name}`, c.name);
      const index = getSpec().constraints.length - 1;
      poses.choose(`constraints.${index}.q`);
      seek(c.at);
      draw();
      return;
    }
    pause();
    mode = mode === type ? null : type;
    message = '';
    draw();
  }

  // A click in the scene while placing: a body (its point under the pointer) or the floor.
  const raycaster = new THREE.Raycaster();
  const canvas = viewport.renderer.domElement;
  let press = null;
  canvas.addEventListener('pointerdown', (e) => { press = mode ? { x: e.clientX, y: e.clientY } : null; });
  canvas.addEventListener('pointerup', (e) => {
    if (!mode || !press || Math.hypot(e.clientX - press.x, e.clientY - press.y) > 4) return;
    press = null;
    const rect = canvas.getBoundingClientRect();
    raycaster.setFromCamera(new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1), viewport.camera);
    place(raycaster.ray);
  });
  window.addEventListener('keydown', (e) => { if (mode && e.key === 'Escape') { mode = null; draw(); } });

  function place(ray) {
    const schema = schemaNow();
    const motion = motionOfSpec();
    const spec = getSpec();
    if (!schema || !motion) { mode = null; draw(); return; }
    if (mode === 'point') {
      const hit = viewport.bodies && raycaster.intersectObjects(viewport.bodies.children, true).find((h) => bodyOf(h.object));
      if (!hit) { message = 'No body there: click on the figure (Esc cancels).'; draw(); return; }
      const node = bodyOf(hit.object);
      const offset = node.worldToLocal(hit.point.clone()).toArray();
      const c = pointConstraint(schema, { spec, motion, time: getTime(), body: node.userData.body, offset, world: hit.point.toArray() });
      mode = null;
      edit(withConstraint(spec.constraints, c), `add ${c.name}`, c.name);
      seek(c.at);
    } else if (mode === 'obstacle') {
      const floor = viewport.scene.getObjectByName('ground')?.position.y ?? 0; // the floor as drawn (lowered under a figure below y = 0)
      const at = ray.intersectPlane(new THREE.Plane(new THREE.Vector3(0, 1, 0), -floor), new THREE.Vector3());
      if (!at) { message = 'Not on the floor: click lower in the view (Esc cancels).'; draw(); return; }
      const c = obstacleConstraint(schema, { spec, x: at.x });
      mode = null;
      edit(withConstraint(spec.constraints, c), `add ${c.name}`, c.name);
    }
    draw();
  }

  function bodyOf(o) {
    for (let n = o; n; n = n.parent) if (n.userData?.body) return n;
    return null;
  }

  el.addEventListener('click', (e) => {
    const t = e.target.closest('button, li');
    if (!t) return;
    if (t.dataset.add) { add(t.dataset.add); return; }
    if (t.dataset.act === 'cancel') { mode = null; draw(); return; }
    if (t.dataset.remove !== undefined) {
      const index = Number(t.dataset.remove);
      const spec = getSpec();
      const row = constraintRows(spec, null)[index];
      edit(withoutConstraint(spec.constraints, index), `remove ${row?.name ?? 'constraint'}`, selected === row?.name ? null : selected);
      draw();
      return;
    }
    if (t.dataset.index !== undefined) select(Number(t.dataset.index));
  });

  bus.on('spec-changed', () => draw());
  bus.on('stale', () => draw());
  bus.on('motion', () => {
    answered = getSpec();
    draw();
    // the handles were laid out again for this motion: the selected point target keeps its gizmo
    const spec = getSpec();
    const index = constraintRows(spec, null).findIndex((r) => r.name === selected);
    const c = spec.constraints?.[index];
    if (c && (c.type === 'point' || c.type === 'com')) handles.select(handleName(c, index));
  });

  return {
    select, add, draw,
    get selected() { return selected; },
    get mode() { return mode; },
    rows: () => constraintRows(getSpec(), answered === getSpec() ? motionOfSpec() : null),
  };
}

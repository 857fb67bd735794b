// Live solving: while a job of this page runs a spacetime solve, the server streams the solver's
// iterates (`iterate` events: {iteration, times, coordinates: {name: [...]}}, jobs.js emits each
// on the bus); each is drawn as the figure in the pose the iterate holds at the playhead time
// (at its middle when no motion is on screen yet), with the path its root body takes, in place of
// the motion on screen, so a person sees the motion take shape and can cancel early. The job's
// result replaces it; a job that ends without one (failed, cancelled) gives the old motion back.
// Posing needs the model's joints (GET /api/models/{name}, or a model given inline in the spec):
// without them nothing is drawn. The last iterates drawn are kept in `log` (for tests and bench/).

import * as THREE from 'three';
import { buildBodies, disposeBodies } from './bodies.js';
import { bodyPoses, hasKinematics } from './kinematics.js';

const LOGGED = 50;
const PATH_COLOR = 0xf0b429;

// The coordinates {name: value} of an iterate at time t: linear between its samples, held at its ends.
export function iterateAt(iterate, t) {
  const times = iterate.times ?? [];
  const n = times.length;
  const out = {};
  if (!n) return out;
  let k = 0;
  if (t >= times[n - 1]) k = n - 1;
  else if (t > times[0]) { while (k < n - 2 && times[k + 1] <= t) k += 1; }
  const next = Math.min(k + 1, n - 1);
  const span = times[next] - times[k];
  const w = next === k || span <= 0 || t <= times[0] ? 0 : Math.min(1, (t - times[k]) / span);
  for (const [name, values] of Object.entries(iterate.coordinates ?? {})) out[name] = values[k] + w * (values[next] - values[k]);
  return out;
}

// api: {model(name)}; state: the session's state (models, motion, time).
export function createIterateView({ bus, viewport, api, state }) {
  const label = document.createElement('div');
  label.className = 'iterate-label';
  label.setAttribute('role', 'status');
  Object.assign(label.style, {
    position: 'absolute', left: '10px', bottom: '10px', pointerEvents: 'none', padding: '3px 8px', borderRadius: '4px',
    background: '#0f1115cc', border: '1px solid #6b552f', color: '#f0b429', font: '12px ui-monospace, Menlo, monospace',
  });
  label.hidden = true;
  viewport.renderer.domElement.parentElement?.append(label);

  const models = new Map(); // model name -> Promise of its full model (or null)
  let jobId = null;         // the job whose iterates are drawn
  let latest = null;        // its latest iterate
  let model = null;         // the full model they are posed with
  let figure = null;        // the figure's bodies, posed
  let path = null;          // the root body's path through the iterate
  let hidden = null;        // the layer hidden while iterates show
  let stale = false;
  let count = 0;
  const log = [];
  viewport.addMoving(() => (figure ? [figure] : []));

  function modelOf(job) {
    const given = job?.spec?.model;
    if (given && typeof given === 'object') return Promise.resolve(hasKinematics(given) ? given : null);
    const name = typeof given === 'string' ? given : state.motion?.model?.name;
    if (!name || !(state.models ?? []).some((m) => m.name === name)) return Promise.resolve(null); // no 404 provoked
    if (!models.has(name)) models.set(name, api.model(name).then((m) => (hasKinematics(m) ? m : null), () => null));
    return models.get(name);
  }

  const rootOf = (m) => (m.bodies.find((b) => !b.parent) ?? m.bodies[0]).name;
  // The playhead's time while a motion is on screen; else the iterate's middle (its start is often held).
  const when = (it) => (state.motion && state.motionJobId ? state.time : ((it.times[0] ?? 0) + (it.times.at(-1) ?? 0)) / 2);

  function pose(t) {
    if (!figure || !latest) return;
    const poses = bodyPoses(model, iterateAt(latest, t));
    for (const node of figure.children) {
      const p = poses[node.userData.body];
      if (!p) continue;
      node.position.fromArray(p.position);
      const [w, x, y, z] = p.quaternion;
      node.quaternion.set(x, y, z, w);
    }
    viewport.requestRender();
  }

  function drawPath() {
    const root = rootOf(model);
    const points = latest.times.map((t) => bodyPoses(model, iterateAt(latest, t))[root].position).flat();
    if (!path) {
      path = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: PATH_COLOR, transparent: true, opacity: 0.8 }));
      path.name = 'iterate-path';
      viewport.scene.add(path);
    }
    path.geometry.dispose();
    path.geometry = new THREE.BufferGeometry().setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  }

  // No motion of this character on screen (a first solve, another kind's): the camera looks at the figure and
  // its path, from where it looks now; a result frames itself when it arrives.
  function frame() {
    const box = new THREE.Box3().setFromObject(figure).union(new THREE.Box3().setFromObject(path));
    if (box.isEmpty()) return;
    const { camera, orbit } = viewport;
    const centre = box.getCenter(new THREE.Vector3());
    const away = camera.position.clone().sub(orbit.target).normalize();
    const fit = Math.max(box.getSize(new THREE.Vector3()).length(), 0.5) / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2));
    orbit.target.copy(centre);
    camera.position.copy(centre).addScaledVector(away, 1.2 * fit);
    orbit.update();
  }

  function show(it, job, m) {
    if (job.id !== jobId || state.job?.id !== job.id) return; // another job took over meanwhile
    if (!m) return;
    if (m !== model) { clearFigure(); model = m; }
    if (!figure) {
      figure = buildBodies(model);
      figure.name = 'iterate';
      viewport.scene.add(figure);
    }
    const layer = viewport.current;
    if (layer && layer !== hidden) { hidden = layer; }
    if (hidden) hidden.group.visible = false;
    latest = it;
    count += 1;
    drawPath();
    const t = when(it);
    pose(t);
    if (count === 1) {
      viewport.setHint(''); // "no result yet" would stand over the figure
      if (!state.motion || stale || state.motion.model?.name !== model.name) frame();
    }
    label.textContent = `solving: iteration ${it.iteration} (live)`;
    label.hidden = false;
    figure.updateMatrixWorld(true);
    const positions = Object.fromEntries(figure.children.map((n) => [n.userData.body, n.getWorldPosition(new THREE.Vector3()).toArray()]));
    log.push({ jobId: job.id, iteration: it.iteration, time: t, at: performance.now(), positions });
    if (log.length > LOGGED) log.shift();
  }

  function clearFigure() {
    if (figure) { viewport.scene.remove(figure); disposeBodies(figure); figure = null; }
    if (path) { viewport.scene.remove(path); path.geometry.dispose(); path.material.dispose(); path = null; }
  }

  // The iterates go; the layer hidden comes back unless a new motion replaced it (or the view is stale).
  function clear() {
    clearFigure();
    if (hidden && hidden === viewport.current) hidden.group.visible = !stale;
    hidden = null;
    latest = null;
    model = null;
    label.hidden = true;
    viewport.requestRender();
  }

  bus.on('iterate', ({ iterate, job }) => {
    if (!job?.id || !Array.isArray(iterate?.times) || !iterate.times.length) return;
    if (job.id !== jobId) { clear(); jobId = job.id; count = 0; }
    modelOf(job).then((m) => show(iterate, job, m), () => {});
  });
  bus.on('time', (t) => { if (figure) pose(t); });
  bus.on('motion', () => { if (figure || hidden) clear(); jobId = null; });
  bus.on('stale', (on) => { stale = on; });
  bus.on('job', (job) => {
    // a job that ends without a motion, or another job on screen: its iterates go
    const ended = job?.id === jobId && ['failed', 'cancelled'].includes(job.status);
    if (jobId && (ended || job?.id !== jobId)) { clear(); jobId = null; }
  });

  return {
    get jobId() { return jobId; }, get latest() { return latest; }, get count() { return count; },
    get drawn() { return Boolean(figure); }, log,
  };
}

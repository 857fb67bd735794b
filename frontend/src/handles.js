// Constraint handles: the Motion's handles drawn as markers the user can drag with a
// TransformControls gizmo. A handle's `bind` maps world axes to spec fields; only those axes
// get arrows. The drag start is saved on mouse-down and one edit is committed on mouse-up;
// the gizmo itself never touches the spec.

import * as THREE from 'three';
import { TransformControls } from 'three/addons/controls/TransformControls.js';
import { CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';
import { getPath } from './specpath.js';
import { VIOLATION_COLOR, violatedHandles } from './checks.js';

const AXES = ['x', 'y', 'z'];
const COLORS = ['#5fd38d', '#ffb454', '#6cb6ff', '#f47c7c', '#c79bff'];
const DECIMALS = 4; // 0.1 mm: keeps the spec readable without visible snapping

function makeMarker(handle, color, size) {
  const group = new THREE.Group();
  group.name = `handle_${handle.name}`;
  group.userData.handle = handle.name;
  const mat = new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.9, depthTest: false });
  const ring = new THREE.Mesh(new THREE.TorusGeometry(size, size * 0.12, 8, 40), mat);
  const diamond = new THREE.Mesh(new THREE.OctahedronGeometry(size * 0.45), mat.clone());
  diamond.position.y = size * 2.4;
  const post = new THREE.Mesh(new THREE.CylinderGeometry(size * 0.05, size * 0.05, size * 2.4, 6), mat.clone());
  post.position.y = size * 1.2;
  for (const m of [ring, diamond, post]) { m.renderOrder = 10; m.userData.handle = handle.name; group.add(m); }

  const div = document.createElement('div');
  div.className = 'handle-label';
  div.style.setProperty('--handle-color', color);
  const label = new CSS2DObject(div);
  label.position.y = size * 3.4;
  group.add(label);
  group.userData.labelDiv = div;
  return group;
}

export function createHandles({ viewport, bus, getSpec, commit }) {
  const { scene, camera, renderer, orbit, requestRender } = viewport;
  const root = new THREE.Group();
  root.name = 'handles';
  scene.add(root);

  let gizmo = null; // made when the first handle is selected: building it is a third of the page's start-up

  let handles = [];           // the Motion's handle descriptions
  let missed = new Map();     // handle name -> what the result missed there (its constraint violated), in words
  const markers = new Map();  // name -> marker group
  let selected = null;
  let dragStart = null;
  let layoutKey = null;

  function setLabel(name) {
    const h = handles.find((x) => x.name === name);
    const m = markers.get(name);
    if (!h || !m) return;
    const values = Object.keys(h.bind).map((axis) => `${h.bind[axis]} = ${m.position[axis].toFixed(3)}`);
    const miss = missed.get(name);
    m.userData.labelDiv.textContent = `${h.label || h.name}  ${values.join(', ')}${miss ? `  ${miss}` : ''}`;
    m.userData.labelDiv.classList.toggle('violated', Boolean(miss));
  }

  function select(name) {
    const h = handles.find((x) => x.name === name);
    const m = markers.get(name);
    if (!h || !m) { gizmo?.detach(); selected = null; return; }
    selected = name;
    gizmo ??= makeGizmo();
    gizmo.attach(m);
    gizmo.showX = 'x' in h.bind;
    gizmo.showY = 'y' in h.bind;
    gizmo.showZ = 'z' in h.bind;
    for (const [n, mk] of markers) mk.userData.labelDiv.classList.toggle('selected', n === name);
    requestRender();
  }

  // Handle positions follow the spec (the truth), not the last solved Motion: after an edit
  // the marker stays where it was dropped while the new job runs, and undo moves it back.
  function syncToSpec(spec = getSpec()) {
    for (const h of handles) {
      const m = markers.get(h.name);
      m.position.fromArray(h.position);
      for (const [axis, path] of Object.entries(h.bind)) {
        const v = getPath(spec, path);
        if (typeof v === 'number' && Number.isFinite(v)) m.position[axis] = v;
      }
      setLabel(h.name);
    }
    requestRender();
  }

  // violated: the Motion's violated constraints; a handle whose constraint is among them is drawn red, and its
  // label says by how much and when (why a solve failed, where it failed)
  function setHandles(list = [], violated = []) {
    missed = violatedHandles(list, violated);
    const key = JSON.stringify(list.map((h) => [h.name, h.label, h.bind, missed.has(h.name)]));
    handles = list;
    if (key !== layoutKey) {
      layoutKey = key;
      gizmo?.detach();
      for (const m of markers.values()) {
        root.remove(m);
        m.traverse((o) => { o.geometry?.dispose(); o.material?.dispose(); });
        m.userData.labelDiv.remove();
      }
      markers.clear();
      const size = Math.min(Math.max(viewport.sceneRadius * 0.06, 0.02), 0.3);
      list.forEach((h, i) => {
        const m = makeMarker(h, missed.has(h.name) ? VIOLATION_COLOR : COLORS[i % COLORS.length], size);
        markers.set(h.name, m);
        root.add(m);
      });
    }
    syncToSpec();
    // Keep the selection across solves; otherwise pick the last handle (the goal, usually).
    const keep = selected && markers.has(selected) ? selected : list.at(-1)?.name;
    select(keep ?? null);
  }

  function makeGizmo() {
    const gizmo = new TransformControls(camera, renderer.domElement);
    gizmo.setSpace('world');
    gizmo.setSize(0.9);
    scene.add(gizmo.getHelper());
    gizmo.addEventListener('change', () => requestRender());
    gizmo.addEventListener('dragging-changed', (e) => { orbit.enabled = !e.value; });
    gizmo.addEventListener('mouseDown', () => {
      const m = markers.get(selected);
      dragStart = m ? m.position.clone() : null;
    });
    gizmo.addEventListener('objectChange', () => {
      const h = handles.find((x) => x.name === selected);
      const m = markers.get(selected);
      if (!h || !m || !dragStart) return;
      for (const axis of AXES) if (!(axis in h.bind)) m.position[axis] = dragStart[axis]; // unbound axes stay put
      setLabel(h.name);
      bus.emit('handle-drag', { name: h.name, position: m.position.toArray() });
    });
    gizmo.addEventListener('mouseUp', () => {
      const h = handles.find((x) => x.name === selected);
      const m = markers.get(selected);
      const start = dragStart;
      dragStart = null;
      if (!h || !m || !start || m.position.distanceTo(start) < 1e-9) return;
      const values = {};
      for (const [axis, path] of Object.entries(h.bind)) values[path] = Number(m.position[axis].toFixed(DECIMALS));
      commit(values, `move ${h.name}`);
    });
    return gizmo;
  }

  // Clicking a marker (press and release without moving) selects it for the gizmo.
  const raycaster = new THREE.Raycaster();
  let press = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { press = { x: e.clientX, y: e.clientY }; });
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!press || Math.hypot(e.clientX - press.x, e.clientY - press.y) > 4 || gizmo?.dragging) return;
    press = null;
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hit = raycaster.intersectObjects([...markers.values()], true).find((i) => i.object.userData.handle);
    if (hit) select(hit.object.userData.handle);
  });

  // Where the gizmo's arrow for `axis` ('X', 'Y' or 'Z') is on screen, on its positive side:
  // the centre of the invisible picker mesh that TransformControls raycasts against.
  function gizmoArrowWorld(axis = 'X') {
    if (!selected || !gizmo) return null;
    const helper = gizmo.getHelper();
    helper.updateMatrixWorld(true);
    const dir = new THREE.Vector3(axis === 'X' ? 1 : 0, axis === 'Y' ? 1 : 0, axis === 'Z' ? 1 : 0);
    let best = null;
    helper.traverse((o) => {
      if (!o.isMesh || o.name !== axis || o.parent !== gizmo._gizmo.picker.translate) return;
      o.geometry.computeBoundingBox();
      const c = o.geometry.boundingBox.getCenter(new THREE.Vector3()).applyMatrix4(o.matrixWorld);
      if (!best || c.dot(dir) > best.dot(dir)) best = c;
    });
    return best?.toArray() ?? null;
  }

  return {
    setHandles, syncToSpec, select, gizmoArrowWorld,
    get selected() { return selected; },
    get dragging() { return Boolean(gizmo?.dragging); },
    positions: () => Object.fromEntries([...markers].map(([n, m]) => [n, m.position.toArray()])),
    missed: () => Object.fromEntries(missed),
  };
}

// The 3D view: scene, lights with shadows, the floor and its grid (floor.js), the current
// Motion and another to compare it with as layers (layer.js), a pose preview, the camera and its
// framing; frames are drawn on demand by renderloop.js.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import { bodyRadius, buildBodies, disposeBodies } from './bodies.js';
import { createLayer, ghostly } from './layer.js';
import { createGround } from './floor.js';
import { createRenderLoop } from './renderloop.js';
import { isSoftwareRenderer } from './resolution.js';

const BACKGROUND = 0x14171c;

export function createViewport(container) {
  // preserveDrawingBuffer lets a test (or a "save image" button) read the canvas back, and lets
  // a frame redraw only part of it. A software renderer pays for MSAA on every pixel: there the
  // edges go unsmoothed (?aa=1 smooths them anyway).
  const params = new URLSearchParams(location.search);
  const software = isSoftwareRenderer();
  const antialias = !software || params.get('aa') === '1';
  const renderer = new THREE.WebGLRenderer({ antialias, preserveDrawingBuffer: true });
  const fullRatio = Math.min(window.devicePixelRatio, 2);
  renderer.setPixelRatio(fullRatio);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.domElement.className = 'viewport-canvas';
  container.append(renderer.domElement);

  const hint = document.createElement('div');
  hint.className = 'viewport-hint';
  container.append(hint);

  const labels = new CSS2DRenderer();
  labels.domElement.className = 'viewport-labels';
  container.append(labels.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.fog = new THREE.Fog(BACKGROUND, 8, 30);

  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 200);
  camera.position.set(0.5, 0.8, 2.5);

  scene.add(new THREE.HemisphereLight(0xbfd4ff, 0x20242b, 1.1));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024); // enough for a figure-sized scene; software WebGL pays per texel
  sun.shadow.bias = -0.0005;
  scene.add(sun, sun.target);
  const { ground, setGrid } = createGround(scene);

  const movers = new Set(); // other things a playback step moves (ghostview.js): () => [objects]
  const loop = createRenderLoop({
    container, renderer, scene, camera, labels, software, params, fullRatio, sun, ground,
    moving: () => [current?.bodies, current?.arrowsGroup, compare?.bodies, compare?.arrowsGroup, ...[...movers].flatMap((f) => f())],
  });
  const { requestRender, addAnimator, stats } = loop;
  const orbit = new OrbitControls(camera, renderer.domElement);
  orbit.addEventListener('change', () => requestRender());

  // --- the current Motion, and one to compare it with ---------------------------------------
  let current = null;        // layer of the current motion
  let compare = null;        // layer of the compared motion (ghost or beside)
  let compareMode = 'off';
  let modelKey = null;
  let characterKey = null;
  let sceneRadius = 1;
  let framed = false;
  let trailChoice = null;    // names of bodies with trails; null: the default choice
  let contactDetail = null;  // full model (contact points in body frames), when the server gives it
  let time = 0;
  let trailsOn = true;
  let arrowsOn = true;

  // Bounds of everything the motion visits (all samples of all bodies, plus its handles).
  function motionBounds(motion, offset = [0, 0, 0]) {
    const box = new THREE.Box3();
    const radius = new Map((motion.model?.bodies ?? []).map((b) => [b.name, bodyRadius(b)]));
    const p = new THREE.Vector3();
    const shift = new THREE.Vector3().fromArray(offset);
    for (const [name, track] of Object.entries(motion.bodies ?? {})) {
      const r = radius.get(name) ?? 0;
      // a stride keeps this quick on long motions; the radius covers the samples skipped
      const stride = Math.max(1, Math.floor(track.position.length / 400));
      for (let i = 0; i < track.position.length; i += stride) {
        p.fromArray(track.position[i]).add(shift);
        box.expandByPoint(p.clone().addScalar(r)).expandByPoint(p.clone().addScalar(-r));
      }
    }
    for (const h of motion.handles ?? []) box.expandByPoint(p.fromArray(h.position));
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, 0, -0.5), new THREE.Vector3(0.5, 1, 0.5));
    return box;
  }

  // Looks at the motion from the front (+z), a little above, so world +x goes to the right.
  function frameBounds(box) {
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    sceneRadius = Math.max(size.length() / 2, 0.25);
    const fov = THREE.MathUtils.degToRad(camera.fov);
    const dist = (sceneRadius * 1.35) / Math.sin(fov / 2) / Math.min(camera.aspect, 1.6);
    camera.position.copy(center).add(new THREE.Vector3(0.15, 0.45, 1).normalize().multiplyScalar(dist));
    camera.near = dist / 100;
    camera.far = dist * 40;
    scene.fog.near = dist * 3;
    scene.fog.far = dist * 15;
    camera.updateProjectionMatrix();
    orbit.target.copy(center);
    orbit.update();
  }

  function placeLights(box) {
    const center = box.getCenter(new THREE.Vector3());
    const r = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.5) * 2;
    sun.position.copy(center).add(new THREE.Vector3(0.6, 1.6, 1.0).multiplyScalar(r));
    sun.target.position.copy(center);
    const cam = sun.shadow.camera;
    cam.left = cam.bottom = -r * 1.5;
    cam.right = cam.top = r * 1.5;
    cam.near = 0.01;
    cam.far = r * 6;
    cam.updateProjectionMatrix();
  }

  frameBounds(new THREE.Box3(new THREE.Vector3(-0.5, 0, -0.3), new THREE.Vector3(1.5, 0.5, 0.3))); // until a motion comes

  // Few bodies: every trail; a figure: the root and the extremities' first two (feet, say)
  // would be a guess, so only the first body. The page offers the rest to pick.
  const defaultTrails = (motion) => {
    const names = Object.keys(motion.bodies ?? {});
    return names.length <= 4 ? names : names.slice(0, 1);
  };
  const trailNames = (motion) => (trailChoice ?? defaultTrails(motion)).filter((n) => n in (motion.bodies ?? {}));
  const arrowLength = () => Math.max(sceneRadius * 0.5, 0.15);

  function updateScene() {
    const boxes = [current && motionBounds(current.motion), compare && motionBounds(compare.motion, compare.group.position.toArray())].filter(Boolean);
    if (!boxes.length) return;
    const box = boxes.reduce((a, b) => a.union(b));
    ground.position.y = Math.min(0, box.min.y); // the floor stays at y = 0 unless something goes below it
    placeLights(box);
  }

  function setMotion(motion) {
    const key = JSON.stringify(motion.model ?? null);
    const reuse = key === modelKey ? current?.bodies : null;
    current?.dispose({ keepBodies: Boolean(reuse) });
    modelKey = key;
    current = createLayer(scene, motion, { bodies: reuse, modelDetail: contactDetail });
    // A new character deserves a new view; an edit of the same one keeps the camera still
    // (its shapes may change size with the spec, as the particle's radius does).
    const character = JSON.stringify([motion.model?.name, (motion.model?.bodies ?? []).map((b) => b.name)]);
    if (character !== characterKey) { characterKey = character; framed = false; trailChoice = null; }
    if (!framed) { frameBounds(motionBounds(motion)); framed = true; }
    current.setTrailBodies(trailNames(motion));
    current.setContacts(contactDetail, arrowLength());
    current.trails.visible = trailsOn;
    current.arrowsGroup.visible = arrowsOn;
    if (compare) setCompare(compare.motion, compareMode);
    updateScene();
    current.seek(time);
    requestRender();
  }

  // Side by side: the other motion moved along the horizontal axis the motions extend least in,
  // by that extent plus a margin, so the two never overlap.
  function besideOffset(a, b) {
    const box = motionBounds(a).union(motionBounds(b));
    const size = box.getSize(new THREE.Vector3());
    const axis = size.z <= size.x ? 'z' : 'x';
    const gap = Math.max(size[axis] * 1.3, 0.25 * Math.max(size.x, size.z), 0.3);
    return axis === 'z' ? [0, 0, -gap] : [gap, 0, 0];
  }

  function setCompare(motion, mode = 'ghost') {
    compare?.dispose();
    compare = null;
    compareMode = mode;
    if (motion && mode !== 'off') {
      const offset = mode === 'beside' && current ? besideOffset(current.motion, motion) : [0, 0, 0];
      compare = createLayer(scene, motion, { ghost: true, offset, modelDetail: contactDetail });
      compare.setTrailBodies(trailNames(motion));
      compare.setContacts(contactDetail, arrowLength());
      compare.trails.visible = trailsOn;
      compare.arrowsGroup.visible = arrowsOn;
      compare.seek(time);
    }
    updateScene();
    requestRender();
  }

  // A small step forward (playing, stepping, scrubbing on) redraws only where things moved; a
  // step back shortens the trails everywhere, and a leap draws a long stretch of them: all of it.
  function seek(t) {
    const step = t - time;
    time = t;
    current?.seek(t);
    compare?.seek(t);
    requestRender({ partial: step >= 0 && step <= 0.25 });
  }

  // A still pose (from the pose sliders) drawn as a ghost of the current character.
  let preview = null;
  function setPosePreview(poses) {
    if (!poses || !current) {
      if (preview) { scene.remove(preview); disposeBodies(preview); preview = null; requestRender(); }
      return;
    }
    if (!preview) {
      preview = buildBodies(current.motion.model);
      preview.name = 'pose-preview';
      ghostly(preview, 0.5);
      scene.add(preview);
    }
    for (const node of preview.children) {
      const pose = poses[node.userData.body];
      if (!pose) continue;
      node.position.fromArray(pose.position);
      const [w, x, y, z] = pose.quaternion;
      node.quaternion.set(x, y, z, w);
    }
    requestRender();
  }

  // World point -> CSS pixels in page (client) coordinates, for tests and overlays.
  function project(xyz) {
    const v = new THREE.Vector3(...xyz).project(camera);
    const rect = renderer.domElement.getBoundingClientRect();
    return { x: rect.left + ((v.x + 1) / 2) * rect.width, y: rect.top + ((1 - v.y) / 2) * rect.height };
  }

  return {
    scene, camera, renderer, orbit, stats,
    requestRender, addAnimator, setMotion, setCompare, seek, project, setPosePreview,
    addMoving: (f) => { movers.add(f); return () => movers.delete(f); },
    renderNow: loop.renderNow,
    reframe: () => { if (current) frameBounds(motionBounds(current.motion)); requestRender(); },
    get sceneRadius() { return sceneRadius; },
    get bodies() { return current?.bodies ?? null; },
    get current() { return current; },
    get compare() { return compare; },
    get trailBodies() { return current ? trailNames(current.motion) : []; },
    setTrailBodies(names) {
      trailChoice = [...names];
      current?.setTrailBodies(trailNames(current.motion));
      compare?.setTrailBodies(trailNames(compare.motion));
      seek(time);
    },
    // The full model of the current character (contact points in body frames), if the server has it.
    setModelDetail(detail) {
      contactDetail = detail;
      current?.setContacts(detail, arrowLength());
      compare?.setContacts(detail, arrowLength());
      seek(time);
    },
    setShadows(on) { renderer.shadowMap.enabled = on; scene.traverse((o) => { if (o.material) o.material.needsUpdate = true; }); requestRender(); },
    setGrid(on) { setGrid(on); requestRender(); },
    setTrails(on) { trailsOn = on; for (const l of [current, compare]) if (l) l.trails.visible = on; requestRender(); },
    setArrows(on) { arrowsOn = on; for (const l of [current, compare]) if (l) l.arrowsGroup.visible = on; requestRender(); },
    // A sentence over the view (e.g. "Solving…" before the first motion); '' hides it.
    setHint(text) { hint.textContent = text; hint.hidden = !text; },
  };
}

// The 3D view: scene, lights with shadows, the floor and its grid (floor.js), the current
// Motion and another to compare it with as layers (layer.js), a pose preview, the camera, its
// framing (on every new motion) and its optional follow of the root body; frames are drawn on
// demand by renderloop.js.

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
  const compareLabel = document.createElement('div');
  compareLabel.className = 'compare-label';
  compareLabel.hidden = true;
  container.append(compareLabel);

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
  // A view much narrower or wider than when it was framed (a phone turned, the window resized)
  // cuts the motion off at the sides: frame it again. (The render loop's observer, made first,
  // has set the camera's new aspect by now.)
  new ResizeObserver(() => {
    if (current && framedAspect && Math.abs(Math.log(camera.aspect / framedAspect)) > 0.3) { frame({ keepDirection: true }); requestRender(); }
  }).observe(container);
  const orbit = new OrbitControls(camera, renderer.domElement);
  orbit.addEventListener('change', () => requestRender());

  // --- the current Motion, and one to compare it with ---------------------------------------
  let current = null;        // layer of the current motion
  let compare = null;        // layer of the compared motion (ghost or beside)
  let compareMode = 'off';
  let modelKey = null;
  let characterKey = null;
  let sceneRadius = 1;
  let framedAspect = null;   // the view's aspect when it was last framed
  let following = false;     // the camera keeps the root body where it is on screen
  let lastRoot = null;       // where the root body was at the last seek (following)
  let trailChoice = null;    // names of bodies with trails; null: the default choice
  let contactDetail = null;  // full model (contact points in body frames), when the server gives it
  let time = 0;
  let trailsOn = true;
  let arrowsOn = true;

  // The body the camera follows: the model's first body without a parent (the pelvis, the base),
  // else the motion's first body.
  function rootBody(motion) {
    const bodies = motion?.model?.bodies ?? [];
    const name = (bodies.find((b) => !b.parent) ?? bodies[0])?.name;
    return name && motion.bodies?.[name] ? name : Object.keys(motion?.bodies ?? {})[0] ?? null;
  }
  function rootNow() {
    const name = current && rootBody(current.motion);
    const node = name && current.bodies.children.find((o) => o.userData.body === name);
    return node ? node.getWorldPosition(new THREE.Vector3()) : null;
  }

  // Bounds of everything the motion visits (all samples of all bodies, plus its handles). With
  // `around` (a point), the figure's extent as it travels: every body relative to the root body
  // at the same sample, placed around that point (what a following camera must hold).
  function motionBounds(motion, offset = [0, 0, 0], around = null) {
    const box = new THREE.Box3();
    const radius = new Map((motion.model?.bodies ?? []).map((b) => [b.name, bodyRadius(b)]));
    const p = new THREE.Vector3();
    const shift = new THREE.Vector3().fromArray(offset);
    const root = around && motion.bodies?.[rootBody(motion)]?.position;
    const q = new THREE.Vector3();
    for (const [name, track] of Object.entries(motion.bodies ?? {})) {
      const r = radius.get(name) ?? 0;
      // a stride keeps this quick on long motions; the radius covers the samples skipped
      const stride = Math.max(1, Math.floor(track.position.length / 400));
      for (let i = 0; i < track.position.length; i += stride) {
        p.fromArray(track.position[i]).add(shift);
        if (root?.[i]) p.sub(q.fromArray(root[i])).add(around).setY(track.position[i][1]);
        box.expandByPoint(p.clone().addScalar(r)).expandByPoint(p.clone().addScalar(-r));
      }
    }
    if (!root) for (const h of motion.handles ?? []) box.expandByPoint(p.fromArray(h.position));
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, 0, -0.5), new THREE.Vector3(0.5, 1, 0.5));
    return box;
  }

  // Looks at the motion from the front (+z), a little above, so world +x goes to the right; with
  // keepDirection, from where the camera looks now (an orbit the person chose is kept).
  const FRONT = new THREE.Vector3(0.15, 0.45, 1).normalize();
  function frameBounds(box, { keepDirection = false } = {}) {
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    sceneRadius = Math.max(size.length() / 2, 0.25);
    const fov = THREE.MathUtils.degToRad(camera.fov);
    const dist = (sceneRadius * 1.35) / Math.sin(fov / 2) / Math.min(camera.aspect, 1.6);
    const dir = keepDirection ? camera.position.clone().sub(orbit.target).normalize() : FRONT.clone();
    if (!(dir.lengthSq() > 0.5)) dir.copy(FRONT);
    camera.position.copy(center).add(dir.multiplyScalar(dist));
    camera.near = dist / 100;
    camera.far = dist * 40;
    scene.fog.near = dist * 3;
    scene.fog.far = dist * 15;
    camera.updateProjectionMatrix();
    orbit.target.copy(center);
    orbit.update();
    framedAspect = camera.aspect;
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
    // Every new motion is framed (a walk after a 47 m flight is not a speck); a new character
    // from the front, the same one from where the person orbited to.
    const character = JSON.stringify([motion.model?.name, (motion.model?.bodies ?? []).map((b) => b.name)]);
    const sameCharacter = character === characterKey;
    if (!sameCharacter) { characterKey = character; trailChoice = null; }
    current.seek(time);
    frame({ keepDirection: sameCharacter });
    current.setTrailBodies(trailNames(motion));
    current.setContacts(contactDetail, arrowLength());
    current.trails.visible = trailsOn;
    current.arrowsGroup.visible = arrowsOn;
    if (compare) setCompare(compare.motion, compareMode);
    updateScene();
    current.seek(time);
    requestRender();
  }

  // Side by side: the other motion moved to the right on screen (the camera's right, flattened onto
  // the floor) until all it visits lies right of all the current one visits, plus a margin; moved
  // along the floor's depth instead it would stand behind the first, hidden by it.
  function besideOffset(a, b) {
    camera.updateMatrixWorld();
    const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0).setY(0);
    if (right.lengthSq() < 1e-6) right.set(1, 0, 0);
    right.normalize();
    const along = (box) => {
      const c = box.getCenter(new THREE.Vector3()).dot(right);
      const s = box.getSize(new THREE.Vector3());
      const half = (Math.abs(right.x) * s.x + Math.abs(right.z) * s.z) / 2;
      return [c - half, c + half];
    };
    const [, aMax] = along(motionBounds(a));
    const [bMin, bMax] = along(motionBounds(b));
    const shift = aMax - bMin + Math.max(0.15 * (bMax - bMin), 0.2);
    return right.multiplyScalar(shift).toArray();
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
      // Both in view, from where the camera looks now.
      if (mode === 'beside' && current && !following) frameBounds(motionBounds(current.motion).union(motionBounds(motion, offset)), { keepDirection: true });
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
    const moved = following && follow();
    requestRender({ partial: !moved && step >= 0 && step <= 0.25 });
  }

  // Following: the camera and its target move with the root body along the floor (not up and
  // down: a hop would shake the view). Returns whether the camera moved.
  function follow() {
    const now = rootNow();
    if (!now) return false;
    const was = lastRoot;
    lastRoot = now;
    if (!was) return false;
    const d = now.clone().sub(was).setY(0);
    if (d.lengthSq() === 0) return false;
    camera.position.add(d);
    orbit.target.add(d);
    orbit.update();
    return true;
  }

  // The whole motion in view; following, the figure around where its root is now.
  function frame({ keepDirection = false } = {}) {
    if (!current) return;
    const root = following ? rootNow() : null;
    frameBounds(motionBounds(current.motion, [0, 0, 0], root), { keepDirection });
    lastRoot = root;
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
    reframe: () => { frame({ keepDirection: true }); requestRender(); },
    // Follow the root body (View tab); turning it on frames the figure around where it is.
    setFollow(on) {
      following = Boolean(on);
      lastRoot = null;
      frame({ keepDirection: true });
      requestRender();
    },
    get following() { return following; },
    rootBody: () => (current ? rootBody(current.motion) : null),
    // The figure of another kind than the spec's is not shown (a kind picked, not solved yet).
    setStale(on) {
      for (const l of [current, compare]) if (l) l.group.visible = !on;
      requestRender();
    },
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
    // Which two jobs are compared, named over the view; '' hides it.
    setCompareLabel(text) { compareLabel.textContent = text; compareLabel.hidden = !text; },
  };
}

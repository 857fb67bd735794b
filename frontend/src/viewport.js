// The 3D view: scene, lights with shadows, floor and grid, the bodies of the current Motion,
// and the render loop. Rendering is on demand: requestRender() draws one frame; animators
// (playback while playing) keep frames coming only as long as they ask for them.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import { buildBodies, disposeBodies, bodyRadius } from './bodies.js';
import { createPlayer, motionToClip } from './playback.js';

const BACKGROUND = 0x14171c;

export function createViewport(container) {
  // preserveDrawingBuffer lets a test (or a "save image" button) read the canvas back.
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFSoftShadowMap;
  renderer.domElement.className = 'viewport-canvas';
  container.append(renderer.domElement);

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
  sun.shadow.mapSize.set(2048, 2048);
  sun.shadow.bias = -0.0005;
  scene.add(sun, sun.target);

  const floor = new THREE.Mesh(
    new THREE.PlaneGeometry(200, 200),
    new THREE.MeshStandardMaterial({ color: 0x1d2128, roughness: 0.95 }),
  );
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  const grid = new THREE.GridHelper(20, 200, 0x3a4250, 0x262b33);
  grid.material.transparent = true;
  grid.material.opacity = 0.8;
  const ground = new THREE.Group();
  ground.add(floor, grid);
  grid.position.y = 0.0005; // above the floor, so the lines do not flicker through it
  scene.add(ground);

  const axes = new THREE.AxesHelper(0.25); // x red, y green, z blue: which way the bind axes go
  axes.position.y = 0.001;
  ground.add(axes);

  const orbit = new OrbitControls(camera, renderer.domElement);
  orbit.addEventListener('change', () => requestRender());

  // --- render on demand -------------------------------------------------------------------
  const animators = new Set();
  const stats = { framesRendered: 0 };
  let scheduled = false;
  let lastNow = null;

  function requestRender() {
    if (scheduled) return;
    scheduled = true;
    requestAnimationFrame(frame);
  }

  function frame(now) {
    scheduled = false;
    const dt = lastNow === null ? 0 : Math.min((now - lastNow) / 1000, 0.1);
    for (const step of [...animators]) step(dt);
    renderer.render(scene, camera);
    labels.render(scene, camera);
    stats.framesRendered += 1;
    if (animators.size) { lastNow = now; requestRender(); } else { lastNow = null; }
  }

  // An animator is called with dt (s) once per frame until removed; returns the remover.
  function addAnimator(step) {
    animators.add(step);
    requestRender();
    return () => animators.delete(step);
  }

  function resize() {
    const { clientWidth: w, clientHeight: h } = container;
    if (w === 0 || h === 0) return;
    renderer.setSize(w, h);
    labels.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestRender();
  }
  new ResizeObserver(resize).observe(container);
  resize();

  // --- the current Motion -----------------------------------------------------------------
  let bodies = null;
  let modelKey = null;
  let characterKey = null;
  let player = null;
  let sceneRadius = 1;
  let framed = false;
  let current = null;

  // Bounds of everything the motion visits (all samples of all bodies, plus its handles).
  function motionBounds(motion) {
    const box = new THREE.Box3();
    const radius = new Map((motion.model?.bodies ?? []).map((b) => [b.name, bodyRadius(b)]));
    const p = new THREE.Vector3();
    for (const [name, track] of Object.entries(motion.bodies ?? {})) {
      const r = radius.get(name) ?? 0;
      for (const xyz of track.position) {
        p.fromArray(xyz);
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
    camera.far = dist * 20;
    camera.updateProjectionMatrix();
    orbit.target.copy(center);
    orbit.update();
  }

  function placeLights(box) {
    const center = box.getCenter(new THREE.Vector3());
    const r = Math.max(sceneRadius, 0.5) * 2;
    sun.position.copy(center).add(new THREE.Vector3(0.6, 1.6, 1.0).multiplyScalar(r));
    sun.target.position.copy(center);
    const cam = sun.shadow.camera;
    cam.left = cam.bottom = -r * 1.5;
    cam.right = cam.top = r * 1.5;
    cam.near = 0.01;
    cam.far = r * 6;
    cam.updateProjectionMatrix();
  }

  function setMotion(motion) {
    current = motion;
    const key = JSON.stringify(motion.model ?? null);
    if (key !== modelKey) {
      if (bodies) { scene.remove(bodies); disposeBodies(bodies); }
      bodies = buildBodies(motion.model);
      scene.add(bodies);
      modelKey = key;
    }
    // A new character deserves a new view; an edit of the same one keeps the camera still
    // (its shapes may change size with the spec, as the particle's radius does).
    const character = JSON.stringify([motion.model?.name, (motion.model?.bodies ?? []).map((b) => b.name)]);
    if (character !== characterKey) { characterKey = character; framed = false; }
    player?.dispose();
    player = createPlayer(bodies, motionToClip(motion));
    const box = motionBounds(motion);
    // The floor stays at y = 0 unless something goes below it.
    ground.position.y = Math.min(0, box.min.y);
    if (!framed) { frameBounds(box); framed = true; }
    placeLights(box);
    requestRender();
  }

  function seek(t) {
    player?.seek(t);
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
    requestRender, addAnimator, setMotion, seek, project,
    reframe: () => { if (current) frameBounds(motionBounds(current)); requestRender(); },
    get sceneRadius() { return sceneRadius; },
    get bodies() { return bodies; },
    setShadows(on) { renderer.shadowMap.enabled = on; scene.traverse((o) => { if (o.material) o.material.needsUpdate = true; }); requestRender(); },
    setGrid(on) { grid.visible = on; axes.visible = on; requestRender(); },
  };
}

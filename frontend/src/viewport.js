// The 3D view: scene, lights with shadows, floor and grid, the bodies of the current Motion,
// and the render loop. Rendering is on demand: requestRender() draws one frame; animators
// (playback while playing) keep frames coming only as long as they ask for them.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import { buildBodies, disposeBodies, bodyRadius } from './bodies.js';
import { createPlayer, motionToClip } from './playback.js';

const BACKGROUND = 0x14171c;

// A lit, shadow-receiving floor with 10 cm and 1 m grid lines, anti-aliased with screen-space
// derivatives and faded out where the cells get smaller than a few pixels.
function gridFloorMaterial(uniforms) {
  const material = new THREE.MeshStandardMaterial({ color: 0x1a1d23, roughness: 0.95 });
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    shader.vertexShader = shader.vertexShader
      .replace('#include <common>', '#include <common>\nvarying vec3 vGridPos;')
      .replace('#include <begin_vertex>', '#include <begin_vertex>\nvGridPos = (modelMatrix * vec4(transformed, 1.0)).xyz;');
    shader.fragmentShader = shader.fragmentShader
      .replace('#include <common>', `#include <common>
        varying vec3 vGridPos;
        uniform float uGridOpacity;
        uniform vec3 uGridMinor;
        uniform vec3 uGridMajor;
        float gridLine(vec2 p, float spacing) {
          vec2 q = p / spacing;
          vec2 w = fwidth(q);
          vec2 g = abs(fract(q - 0.5) - 0.5) / max(w, vec2(1e-4));
          return (1.0 - min(min(g.x, g.y), 1.0)) * (1.0 - smoothstep(0.12, 0.4, max(w.x, w.y)));
        }`)
      .replace('#include <color_fragment>', `#include <color_fragment>
        diffuseColor.rgb = mix(diffuseColor.rgb, uGridMinor, uGridOpacity * gridLine(vGridPos.xz, 0.1));
        diffuseColor.rgb = mix(diffuseColor.rgb, uGridMajor, uGridOpacity * gridLine(vGridPos.xz, 1.0));`);
  };
  return material;
}

export function createViewport(container) {
  // preserveDrawingBuffer lets a test (or a "save image" button) read the canvas back.
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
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

  // The grid is drawn by the floor's own shader rather than with GridHelper lines: lines that
  // pass behind the camera vanish in some software renderers (SwiftShader), triangles do not.
  const gridUniforms = {
    uGridOpacity: { value: 1 },
    uGridMinor: { value: new THREE.Color(0x2f3540) },
    uGridMajor: { value: new THREE.Color(0x4a5362) },
  };
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(400, 400), gridFloorMaterial(gridUniforms));
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  const ground = new THREE.Group();
  ground.add(floor);
  scene.add(ground);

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
    const dt = lastNow === null ? 0 : Math.min((now - lastNow) / 1000, 0.25); // no leap after a hidden tab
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
    camera.far = dist * 40;
    scene.fog.near = dist * 3;
    scene.fog.far = dist * 15;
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

  frameBounds(new THREE.Box3(new THREE.Vector3(-0.5, 0, -0.3), new THREE.Vector3(1.5, 0.5, 0.3))); // until a motion comes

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
    setTrails(motion);
    const box = motionBounds(motion);
    // The floor stays at y = 0 unless something goes below it.
    ground.position.y = Math.min(0, box.min.y);
    if (!framed) { frameBounds(box); framed = true; }
    placeLights(box);
    requestRender();
  }

  // The path of every body over the whole motion, faint, so a still frame shows where it goes.
  const trails = new THREE.Group();
  trails.name = 'trails';
  scene.add(trails);
  function setTrails(motion) {
    for (const line of trails.children) { line.geometry.dispose(); line.material.dispose(); }
    trails.clear();
    const colors = new Map((motion.model?.bodies ?? []).map((b) => [b.name, b.geometry?.[0]?.color ?? '#8aa4c8']));
    for (const [name, track] of Object.entries(motion.bodies ?? {})) {
      if (track.position.length < 2) continue;
      const geometry = new THREE.BufferGeometry().setAttribute('position', new THREE.Float32BufferAttribute(track.position.flat(), 3));
      const material = new THREE.LineBasicMaterial({ color: colors.get(name), transparent: true, opacity: 0.45 });
      trails.add(new THREE.Line(geometry, material));
    }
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
    setGrid(on) { gridUniforms.uGridOpacity.value = on ? 1 : 0; requestRender(); },
    setTrails(on) { trails.visible = on; requestRender(); },
    // A sentence over the view (e.g. "Solving…" before the first motion); '' hides it.
    setHint(text) { hint.textContent = text; hint.hidden = !text; },
  };
}

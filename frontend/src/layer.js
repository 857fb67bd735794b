// One Motion in the scene: its bodies posed by a clip, the trails of the chosen bodies, and its
// contact-force arrows. The viewport holds two: the current motion, and another to compare it
// with (drawn as a ghost in the same place, or beside it).

import * as THREE from 'three';
import { buildBodies, disposeBodies } from './bodies.js';
import { createPlayer, motionToClip, sampleIndex } from './playback.js';
import { arrowAt, contactArrows, largestForce } from './contacts.js';

const ARROW_COLOR = 0xff5a5a;

export function ghostly(root, opacity) {
  root.traverse((o) => {
    if (!o.isMesh) return;
    o.material = o.material.clone();
    Object.assign(o.material, { transparent: true, opacity, depthWrite: false });
    o.castShadow = false;
  });
}

export function createLayer(scene, motion, { ghost = false, offset = [0, 0, 0], bodies: reuse = null, modelDetail = null } = {}) {
  const group = new THREE.Group();
  group.name = ghost ? 'compare' : 'current';
  group.position.fromArray(offset);
  scene.add(group);

  const bodies = reuse ?? buildBodies(motion.model);
  if (ghost) ghostly(bodies, 0.35);
  group.add(bodies);
  const player = createPlayer(bodies, motionToClip(motion));
  const times = motion.times;

  // Trails: the whole path faint, the part already travelled brighter (same buffer, draw range).
  const trails = new THREE.Group();
  trails.name = 'trails';
  group.add(trails);
  const colors = new Map((motion.model?.bodies ?? []).map((b) => [b.name, b.geometry?.[0]?.color ?? '#8aa4c8']));
  const trailLines = [];
  function setTrailBodies(names) {
    for (const o of trails.children) { o.geometry.dispose(); o.material.dispose(); }
    trails.clear();
    trailLines.length = 0;
    for (const name of names) {
      const track = motion.bodies?.[name];
      if (!track || track.position.length < 2) continue;
      const flat = new Float32Array(track.position.length * 3);
      track.position.forEach((p, i) => flat.set(p, i * 3));
      const color = new THREE.Color(colors.get(name) ?? '#8aa4c8');
      const all = new THREE.Line(new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(flat, 3)),
        new THREE.LineBasicMaterial({ color, transparent: true, opacity: ghost ? 0.2 : 0.3 }));
      const done = new THREE.Line(new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(flat, 3)),
        new THREE.LineBasicMaterial({ color, transparent: true, opacity: ghost ? 0.45 : 0.9 }));
      all.userData.body = done.userData.body = name;
      trails.add(all, done);
      trailLines.push(done);
    }
  }

  // Contact arrows: one per contact point with both a force and a position; lengths share one
  // scale so arrows compare (the longest is `arrowLength` m).
  const arrowsGroup = new THREE.Group();
  arrowsGroup.name = 'contact-arrows';
  group.add(arrowsGroup);
  let arrows = [];
  let missing = [];
  let metresPerNewton = 0;
  function setContacts(detail, arrowLength) {
    for (const a of arrowsGroup.children) a.dispose?.();
    arrowsGroup.clear();
    ({ arrows, missing } = contactArrows(motion, detail));
    const big = largestForce(arrows);
    metresPerNewton = big > 0 ? arrowLength / big : 0;
    for (const a of arrows) {
      const helper = new THREE.ArrowHelper(new THREE.Vector3(0, 1, 0), new THREE.Vector3(), 0.1, ARROW_COLOR);
      helper.name = `contact_${a.point}`;
      helper.userData.point = a.point;
      helper.line.material.depthTest = false;
      helper.cone.material.depthTest = false;
      helper.renderOrder = 5;
      arrowsGroup.add(helper);
    }
  }
  setContacts(modelDetail, 0.3);

  const dir = new THREE.Vector3();
  function seek(t) {
    const local = Math.min(Math.max(t, 0), player.clip.duration);
    player.seek(local);
    const i = sampleIndex(times, local);
    for (const line of trailLines) line.geometry.setDrawRange(0, i + 1);
    arrows.forEach((a, k) => {
      const helper = arrowsGroup.children[k];
      const { origin, force } = arrowAt(a, times, local);
      const size = Math.hypot(...force) * metresPerNewton;
      helper.visible = size > 1e-4;
      if (!helper.visible) return;
      helper.position.fromArray(origin);
      helper.setDirection(dir.fromArray(force).normalize());
      helper.setLength(size, Math.min(size * 0.3, 0.06), Math.min(size * 0.18, 0.035));
      helper.userData.force = force;
    });
  }

  return {
    group, bodies, motion, player, trails, arrowsGroup,
    seek, setTrailBodies, setContacts,
    get arrows() { return arrows; },
    get missingContacts() { return missing; },
    get metresPerNewton() { return metresPerNewton; },
    // Detaches everything; the bodies are kept (not disposed) when the caller reuses them.
    dispose({ keepBodies = false } = {}) {
      player.dispose();
      for (const o of trails.children) { o.geometry.dispose(); o.material.dispose(); }
      for (const a of arrowsGroup.children) a.dispose?.();
      group.remove(bodies);
      scene.remove(group);
      if (!keepBodies) disposeBodies(bodies);
    },
  };
}

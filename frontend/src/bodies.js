// Display geometry -> three.js meshes. The Motion's model says what each body looks like in
// its own frame; this draws exactly that, so a new character needs no new code here.

import * as THREE from 'three';
import { trackNodeName } from './playback.js';

function shape({ type, size }) {
  const [a = 0.05, b = a, c = a] = size;
  switch (type) {
    case 'sphere': return new THREE.SphereGeometry(a, 32, 16);
    case 'box': return new THREE.BoxGeometry(a, b, c);
    // three.js conventions, as the model schema promises: along local y, length of the straight part.
    case 'capsule': return new THREE.CapsuleGeometry(a, b, 8, 24);
    case 'cylinder': return new THREE.CylinderGeometry(a, a, b, 32);
    default: throw new Error(`unknown display geometry type "${type}"`);
  }
}

// A Group whose children are one Object3D per body, named so the clip's tracks bind to them.
export function buildBodies(model) {
  const root = new THREE.Group();
  root.name = `model_${model?.name ?? 'unnamed'}`;
  const materials = new Map();
  const material = (color) => {
    if (!materials.has(color)) {
      materials.set(color, new THREE.MeshStandardMaterial({ color, roughness: 0.45, metalness: 0.1 }));
    }
    return materials.get(color);
  };
  for (const body of model?.bodies ?? []) {
    const node = new THREE.Group();
    node.name = trackNodeName(body.name);
    node.userData.body = body.name;
    for (const g of body.geometry ?? []) {
      const mesh = new THREE.Mesh(shape(g), material(g.color ?? '#8aa4c8'));
      const [px = 0, py = 0, pz = 0] = g.position ?? [];
      const [w = 1, x = 0, y = 0, z = 0] = g.quaternion ?? [];
      mesh.position.set(px, py, pz);
      mesh.quaternion.set(x, y, z, w).normalize();
      mesh.castShadow = true;
      mesh.receiveShadow = true;
      node.add(mesh);
    }
    root.add(node);
  }
  return root;
}

export function disposeBodies(root) {
  root.traverse((o) => {
    if (o.isMesh) { o.geometry.dispose(); o.material.dispose(); }
  });
}

// A conservative radius of each body's shapes, to keep the floor under everything.
export function bodyRadius(body) {
  let r = 0;
  for (const g of body.geometry ?? []) {
    const [a = 0, b = 0, c = 0] = g.size;
    const ext = g.type === 'box' ? Math.hypot(a, b, c) / 2 : g.type === 'sphere' ? a : a + b / 2;
    r = Math.max(r, Math.hypot(...(g.position ?? [0, 0, 0])) + ext);
  }
  return r;
}

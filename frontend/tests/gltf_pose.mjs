// Plays an exported .glb as a viewer would: three.js's GLTFLoader reads it, an AnimationMixer runs its
// animation to each asked-for time, and every node's world pose is printed for the caller to compare
// with the Motion's (tests/unit/motion/test_export_gltf.py does).
// Usage: node tests/gltf_pose.mjs FILE.glb TIMES_JSON   (TIMES_JSON: "[0.0, 1.5]")
// Prints {"poses": [{time, bodies: {name: {position: [x, y, z], quaternion: [w, x, y, z]}}, skins: {name:
// [[x, y, z] per vertex]}}]}.

import { readFile } from 'node:fs/promises';
import { AnimationMixer, LoopOnce, Quaternion, Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const [file, timesJson] = process.argv.slice(2);
const bytes = await readFile(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new GLTFLoader().parseAsync(buffer, '');

// The loader renames nodes to unique, binding-safe names (and a node of one primitive becomes the Mesh
// itself); its associations give back each glTF node.
const bodies = [];
gltf.scene.traverse((object) => {
  const index = gltf.parser.associations.get(object)?.nodes;
  if (index !== undefined) bodies.push([gltf.parser.json.nodes[index].name, object]);
});

const mixer = new AnimationMixer(gltf.scene);
const action = mixer.clipAction(gltf.animations[0]);
action.setLoop(LoopOnce, 1); // a looping action at its last time would wrap to its first
action.clampWhenFinished = true;
action.play();

const poses = JSON.parse(timesJson).map((time) => {
  action.reset(); // played from the start each time: a finished, clamped action stays paused
  mixer.setTime(time);
  gltf.scene.updateMatrixWorld(true);
  const out = {};
  for (const [name, object] of bodies) {
    const p = object.getWorldPosition(new Vector3());
    const q = object.getWorldQuaternion(new Quaternion());
    out[name] = { position: p.toArray(), quaternion: [q.w, q.x, q.y, q.z] };
  }
  // a skinned mesh (a mass-spring body's surface): its vertices where three.js skins them, in the world
  const skins = {};
  gltf.scene.traverse((object) => {
    if (!object.isSkinnedMesh) return;
    const count = object.geometry.attributes.position.count;
    skins[gltf.parser.json.nodes[gltf.parser.associations.get(object).nodes].name] = Array.from({ length: count }, (_, i) =>
      object.getVertexPosition(i, new Vector3()).applyMatrix4(object.matrixWorld).toArray());
  });
  return { time, bodies: out, skins };
});
console.log(JSON.stringify({ poses }));

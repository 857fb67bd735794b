// Forward kinematics of a full model (as the server's model schema writes it: bodies with a
// parent and a joint), so a pose typed with sliders can be drawn before any solve. The
// conventions are the model schema's (backend/physanim/models/schema.py): a body's frame sits at
// its joint and, at zero coordinates, equals the joint frame (joint.position, joint.quaternion in
// the parent frame); revolute turns about `axis`, prismatic slides along it, planar is
// [x, y, theta] in the parent's x-y plane, ball is a quaternion [w, x, y, z] in the joint frame,
// free is [x, y, z, qw, qx, qy, qz] in the world. Pure; checked against the server's
// body_poses in tests/browser/test_frontend_logic.py.

import { Quaternion, Vector3 } from 'three';

const SUFFIXES = { planar: ['x', 'y', 'theta'], ball: ['qw', 'qx', 'qy', 'qz'], free: ['x', 'y', 'z', 'qw', 'qx', 'qy', 'qz'] };
const ONE_DOF = new Set(['revolute', 'prismatic']);
const jointName = (b) => b.joint?.name ?? b.name;

// Whether a model description carries what forward kinematics needs.
export const hasKinematics = (detail) => Array.isArray(detail?.bodies) && detail.bodies.length > 0 && detail.bodies.every((b) => b.joint?.type);

// Coordinate names in the server's order (Model.coordinate_names()).
export function coordinateNames(model) {
  const names = [];
  for (const b of model.bodies) {
    const t = b.joint.type;
    if (SUFFIXES[t]) names.push(...SUFFIXES[t].map((s) => `${jointName(b)}_${s}`));
    else if (ONE_DOF.has(t)) names.push(jointName(b));
  }
  return names;
}

const quat = ([w, x, y, z]) => new Quaternion(x, y, z, w).normalize();

// {body: {position: [x, y, z], quaternion: [w, x, y, z]}} in the world for coordinates q
// ({name: value}); a coordinate not given is 0 (the identity for a quaternion's w).
export function bodyPoses(model, q) {
  const get = (name, fallback = 0) => (typeof q[name] === 'number' ? q[name] : fallback);
  const world = new Map();
  const out = {};
  const pending = [...model.bodies];
  // Parents first, whatever order the model lists its bodies in.
  for (let guard = 0; pending.length && guard <= model.bodies.length; guard++) {
    for (let i = 0; i < pending.length; i++) {
      const b = pending[i];
      if (b.parent && !world.has(b.parent)) continue;
      pending.splice(i--, 1);
      const parent = b.parent ? world.get(b.parent) : { p: new Vector3(), r: new Quaternion() };
      const j = b.joint;
      const n = jointName(b);
      // joint frame in the world
      const p = new Vector3(...(j.position ?? [0, 0, 0])).applyQuaternion(parent.r).add(parent.p);
      const r = parent.r.clone().multiply(quat(j.quaternion ?? [1, 0, 0, 0]));
      const axis = new Vector3(...(j.axis ?? [0, 0, 1])).normalize();
      if (j.type === 'revolute') r.multiply(new Quaternion().setFromAxisAngle(axis, get(n)));
      else if (j.type === 'prismatic') p.add(axis.multiplyScalar(get(n)).applyQuaternion(r));
      else if (j.type === 'planar') {
        p.add(new Vector3(get(`${n}_x`), get(`${n}_y`), 0).applyQuaternion(r));
        r.multiply(new Quaternion().setFromAxisAngle(new Vector3(0, 0, 1), get(`${n}_theta`)));
      } else if (j.type === 'ball') {
        r.multiply(quat([get(`${n}_qw`, 1), get(`${n}_qx`), get(`${n}_qy`), get(`${n}_qz`)]));
      } else if (j.type === 'free') {
        p.set(get(`${n}_x`), get(`${n}_y`), get(`${n}_z`));
        r.copy(quat([get(`${n}_qw`, 1), get(`${n}_qx`), get(`${n}_qy`), get(`${n}_qz`)]));
      }
      world.set(b.name, { p, r });
      out[b.name] = { position: p.toArray(), quaternion: [r.w, r.x, r.y, r.z] };
    }
  }
  if (pending.length) throw new Error(`bodies without a known parent: ${pending.map((b) => b.name).join(', ')}`);
  return out;
}

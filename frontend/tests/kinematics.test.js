// Forward kinematics of the model schema's joints (cross-checked against the server's
// body_poses on the built-in models in tests/browser/test_frontend_logic.py).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { bodyPoses, coordinateNames, hasKinematics } from '../src/kinematics.js';

const close = (a, b, eps = 1e-12) => a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) < eps, `${a} != ${b}`));

// A planar base, a hinge 0.1 m above it, a link 0.5 m long to a slider along its own y.
const model = {
  bodies: [
    { name: 'base', joint: { name: 'root', type: 'planar' } },
    { name: 'arm', parent: 'base', joint: { name: 'hinge', type: 'revolute', position: [0, 0.1, 0], axis: [0, 0, 1] } },
    { name: 'tip', parent: 'arm', joint: { type: 'prismatic', position: [0, 0.5, 0], axis: [0, 1, 0] } },
  ],
};

test('coordinate names follow the server: joint name, or joint_suffix for multi-DOF joints', () => {
  assert.deepEqual(coordinateNames(model), ['root_x', 'root_y', 'root_theta', 'hinge', 'tip']);
  assert.ok(hasKinematics(model));
  assert.ok(!hasKinematics({ name: 'x', bodies: [{ name: 'a', geometry: [] }] }));
});

test('hinge, slider and planar base compose as frames down the tree', () => {
  const p = bodyPoses(model, { root_x: 1, root_y: 0, root_theta: 0, hinge: Math.PI / 2, tip: 0.2 });
  close(p.base.position, [1, 0, 0]);
  close(p.arm.position, [1, 0.1, 0]);
  // the hinge turns the arm's y axis to world -x; the tip sits 0.5 + 0.2 m along it
  close(p.tip.position, [1 - 0.7, 0.1, 0]);
  close(p.arm.quaternion, [Math.SQRT1_2, 0, 0, Math.SQRT1_2]);
  const q = bodyPoses(model, { root_theta: Math.PI / 2 });
  close(q.arm.position, [-0.1, 0, 0]); // the base turned: its y axis points along world -x
});

test('ball and free joints take quaternions [w, x, y, z]; bodies may come before their parents', () => {
  const m = { bodies: [
    { name: 'head', parent: 'torso', joint: { type: 'ball', position: [0, 0.5, 0] } },
    { name: 'torso', joint: { name: 'free', type: 'free' } },
  ] };
  const s = Math.SQRT1_2;
  const p = bodyPoses(m, { free_x: 0, free_y: 1, free_z: 0, free_qw: s, free_qx: s, head_qw: 1 });
  close(p.torso.position, [0, 1, 0]);
  close(p.head.position, [0, 1, 0.5], 1e-12); // torso turned 90 degrees about x: its y is world z
  assert.throws(() => bodyPoses({ bodies: [{ name: 'a', parent: 'ghost', joint: { type: 'fixed' } }] }, {}), /without a known parent: a/);
});

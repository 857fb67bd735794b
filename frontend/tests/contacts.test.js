// Contact arrows: which series are contact forces, where the points are, the force at any time.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { arrowAt, carriedPoint, componentAxis, contactArrows, contactForceSeries, isContactSeries, largestForce } from '../src/contacts.js';

const close = (a, b, eps = 1e-9) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);
const closeVec = (a, b, eps = 1e-9) => a.forEach((v, i) => close(v, b[i], eps));

test('series named contact:<point>:<component> are grouped by point, components on world axes', () => {
  assert.equal(componentAxis('normal'), 1);
  assert.equal(componentAxis('tangent_x'), 0);
  assert.equal(componentAxis('tangent_z'), 2);
  assert.equal(componentAxis('y'), 1);
  assert.equal(componentAxis('fz'), 2);
  assert.equal(componentAxis('torque'), null);
  const series = contactForceSeries({
    ankle: [0], 'contact:heel:normal': [1], 'contact:heel:tangent_x': [2], 'contact:toe:x': [3], 'contact:toe:y': [4],
    'contact:foot:l:z': [5], 'contact:bad': [6], 'contact:odd:spin': [7],
  });
  assert.deepEqual(series, {
    heel: ['contact:heel:tangent_x', 'contact:heel:normal', null],
    toe: ['contact:toe:x', 'contact:toe:y', null],
    'foot:l': [null, null, 'contact:foot:l:z'],
  });
});

function motion() {
  return {
    times: [0, 1, 2],
    forces: { 'contact:heel:normal': [10, 20, 0], 'contact:heel:tangent_x': [0, -5, 0], 'contact:toe:normal': [1, 1, 1], knee: [0, 0, 0] },
    contacts: { heel: { body: 'base', position: [[0, 0, 0], [1, 0, 0], [2, 0, 0]] } },
    bodies: { base: { position: [[0, 0.5, 0], [0, 0.5, 0], [0, 0.5, 0]], quaternion: [[1, 0, 0, 0], [1, 0, 0, 0], [Math.SQRT1_2, 0, 0, Math.SQRT1_2]] } },
  };
}

test('arrows exist where a point has forces and a position; the others are named as missing', () => {
  const { arrows, missing } = contactArrows(motion());
  assert.deepEqual(arrows.map((a) => a.point), ['heel']);
  assert.deepEqual(missing, ['toe']);
  const { origin, force } = arrowAt(arrows[0], [0, 1, 2], 0.5);
  closeVec(origin, [0.5, 0, 0]);
  closeVec(force, [-2.5, 15, 0]);
  closeVec(arrowAt(arrows[0], [0, 1, 2], 2).force, [0, 0, 0]);
  closeVec(arrowAt(arrows[0], [0, 1, 2], 9).origin, [2, 0, 0]); // clamped to the last sample
  close(largestForce(arrows), Math.hypot(5, 20));
});

test('without Motion.contacts, a model\'s body-frame contact point is carried by its body', () => {
  const detail = { bodies: [{ name: 'base', contacts: [{ name: 'toe', position: [0.1, 0, 0] }] }] };
  const { arrows, missing } = contactArrows(motion(), detail);
  assert.deepEqual(arrows.map((a) => a.point).sort(), ['heel', 'toe']);
  assert.deepEqual(missing, []);
  const toe = arrows.find((a) => a.point === 'toe');
  assert.equal(toe.body, 'base');
  closeVec(toe.positions[0], [0.1, 0.5, 0]);
  // at the last sample the base has turned 90 degrees about z: its x axis points along world y
  closeVec(toe.positions[2], [0, 0.6, 0], 1e-12);
  closeVec(carriedPoint({ position: [[1, 2, 3]], quaternion: [[0, 1, 0, 0]] }, [0, 1, 0])[0], [1, 1, 3], 1e-12);
});

test('only "contact:<point>:<component>" series are contact forces', () => {
  const forces = { 'heel.fx': [1], 'contact:heel:normal': [2], ankle_motor: [4] };
  assert.deepEqual(contactForceSeries(forces), { heel: [null, 'contact:heel:normal', null] });
  assert.ok(isContactSeries('contact:a:x') && !isContactSeries('heel.fx') && !isContactSeries('ankle_motor'));
});

// Motion -> AnimationClip: the tracks, their names, the quaternion order and the poses an
// AnimationMixer produces at and between samples.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Group, Object3D, Quaternion, Vector3 } from 'three';
import { createPlayer, motionToClip, quaternionValues, sampleIndex, sampleSeries, timeRange, trackNodeName } from '../src/playback.js';

const s = Math.SQRT1_2;
// Two bodies, three samples; the arm turns 90 degrees about z between samples 1 and 2.
function twoBodyMotion() {
  return {
    kind: 'test',
    times: [0, 0.5, 1],
    coordinates: { x: [0, 0.5, 1] },
    forces: { f: [2, 0, -2] },
    bodies: {
      particle: { position: [[0, 0, 0], [0.5, 0, 0], [1, 0, 0]], quaternion: [[1, 0, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0]] },
      'upper arm': { position: [[0, 1, 0], [0, 1, 0], [0, 2, 0]], quaternion: [[1, 0, 0, 0], [1, 0, 0, 0], [s, 0, 0, s]] },
    },
    model: { name: 't', bodies: [] },
  };
}

function rig(names) {
  const root = new Group();
  const nodes = {};
  for (const n of names) { nodes[n] = new Object3D(); nodes[n].name = trackNodeName(n); root.add(nodes[n]); }
  return { root, nodes };
}

const close = (a, b, eps = 1e-6) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);
const closeVec = (a, b, eps = 1e-6) => a.forEach((v, i) => close(v, b[i], eps));

test('one position track and one quaternion track per body, over the sample times', () => {
  const clip = motionToClip(twoBodyMotion());
  assert.equal(clip.tracks.length, 4);
  const names = clip.tracks.map((t) => t.name).sort();
  assert.deepEqual(names, [`${trackNodeName('particle')}.position`, `${trackNodeName('particle')}.quaternion`,
    `${trackNodeName('upper arm')}.position`, `${trackNodeName('upper arm')}.quaternion`].sort());
  const pos = clip.tracks.find((t) => t.name.endsWith('.position') && t.name.includes('particle'));
  assert.equal(pos.ValueTypeName, 'vector');
  assert.deepEqual(Array.from(pos.times), [0, 0.5, 1]);
  assert.deepEqual(Array.from(pos.values), [0, 0, 0, 0.5, 0, 0, 1, 0, 0]);
  const quat = clip.tracks.find((t) => t.name.endsWith('.quaternion'));
  assert.equal(quat.ValueTypeName, 'quaternion');
  assert.equal(clip.duration, 1);
});

test('track node names survive characters PropertyBinding reserves', () => {
  const name = trackNodeName('arm.left/upper [1]');
  assert.ok(!/[.:/[\]\s]/.test(name), name);
  assert.notEqual(trackNodeName('a'), trackNodeName('b'));
});

test('quaternions go from [w, x, y, z] to three.js (x, y, z, w), normalized, on one hemisphere', () => {
  const v = quaternionValues([[2, 0, 0, 0], [0, 0, 0, 1], [-s, 0, 0, -s]]);
  closeVec(Array.from(v.slice(0, 4)), [0, 0, 0, 1]);
  closeVec(Array.from(v.slice(4, 8)), [0, 0, 1, 0]);
  // -q is the same rotation; it is flipped to stay next to the previous sample.
  closeVec(Array.from(v.slice(8, 12)), [0, 0, s, s]);
});

test('the mixer poses bodies at samples and interpolates between them', () => {
  const m = twoBodyMotion();
  const { root, nodes } = rig(Object.keys(m.bodies));
  const player = createPlayer(root, motionToClip(m));

  player.seek(0.5);
  closeVec(nodes.particle.position.toArray(), [0.5, 0, 0]);
  player.seek(0.25);
  closeVec(nodes.particle.position.toArray(), [0.25, 0, 0]);
  player.seek(1);
  closeVec(nodes.particle.position.toArray(), [1, 0, 0]);
  closeVec(nodes['upper arm'].position.toArray(), [0, 2, 0]);
  // The arm's rotation at t = 1 is 90 degrees about z: its local x points along world y.
  const xAxis = new Vector3(1, 0, 0).applyQuaternion(nodes['upper arm'].quaternion);
  closeVec(xAxis.toArray(), [0, 1, 0]);
  // Halfway through the turn: 45 degrees (slerp, not a lerp of components).
  player.seek(0.75);
  const expected = new Quaternion().setFromAxisAngle(new Vector3(0, 0, 1), Math.PI / 4);
  close(Math.abs(nodes['upper arm'].quaternion.dot(expected)), 1);
  // Seeking back works the same (the page owns the clock: no looping state in the mixer).
  player.seek(0);
  closeVec(nodes.particle.position.toArray(), [0, 0, 0]);
  player.seek(5);
  closeVec(nodes.particle.position.toArray(), [1, 0, 0]);
  player.dispose();
});

test('a malformed motion is refused with a sentence naming the body', () => {
  const m = twoBodyMotion();
  m.bodies.particle.position.pop();
  assert.throws(() => motionToClip(m), /body "particle" has 2 positions for 3 sample times/);
  assert.throws(() => motionToClip({ ...twoBodyMotion(), times: [] }), /no samples/);
  assert.throws(() => motionToClip({ ...twoBodyMotion(), times: [0, 1, 0.5] }), /not increasing/);
});

test('a motion without quaternions plays positions only', () => {
  const m = twoBodyMotion();
  m.bodies = { particle: { position: m.bodies.particle.position, quaternion: [] } };
  const clip = motionToClip(m);
  assert.equal(clip.tracks.length, 1);
});

test('series are read at any time, including a series one shorter than the times', () => {
  const times = [0, 0.5, 1];
  assert.equal(sampleIndex(times, -1), 0);
  assert.equal(sampleIndex(times, 0.5), 1);
  assert.equal(sampleIndex(times, 0.7), 1);
  assert.equal(sampleIndex(times, 2), 2);
  close(sampleSeries(times, [2, 0, -2], 0.25), 1);
  close(sampleSeries(times, [2, 0, -2], 1), -2);
  close(sampleSeries(times, [2, 0], 0.9), 0);
  assert.ok(Number.isNaN(sampleSeries(times, [], 0.3)));
  assert.deepEqual(timeRange({ times: [0.1, 0.2, 0.9] }), { start: 0.1, end: 0.9 });
});

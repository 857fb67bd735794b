// The packed Motion is read back to the same Motion (a Python-packed file is checked against
// its JSON in tests/browser/test_frontend_logic.py); here: layout, precision and refusal.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { unpackMotion } from '../src/packed.js';

// Packs as backend/physanim/api/routes/packed.py does (written independently from its description).
function pack(motion, arrays) {
  const parts = [];
  let size = 0;
  const meta = arrays.map(({ values, dtype, shape }) => {
    const Type = dtype === 'f8' ? Float64Array : Float32Array;
    const data = new Uint8Array(new Type(values.flat()).buffer);
    const padded = new Uint8Array(Math.ceil(data.length / 8) * 8);
    padded.set(data);
    parts.push(padded);
    const m = { dtype, offset: size, length: values.flat().length, shape };
    size += padded.length;
    return m;
  });
  let header = new TextEncoder().encode(JSON.stringify({ motion, arrays: meta }));
  const pad = (8 - ((8 + header.length) % 8)) % 8;
  header = new Uint8Array([...header, ...new Array(pad).fill(32)]);
  const out = new Uint8Array(8 + header.length + size);
  out.set([80, 65, 77, 49]); // PAM1
  new DataView(out.buffer).setUint32(4, header.length, true);
  out.set(header, 8);
  let at = 8 + header.length;
  for (const p of parts) { out.set(p, at); at += p.length; }
  return out.buffer;
}

test('arrays come back in place: float64 exactly, float32 to its precision, shapes kept', () => {
  const times = [0, 0.1, 0.2];
  const position = [[0, 1, 2], [0.1, 1.1, 2.1], [1 / 3, 2 / 3, 1]];
  const motion = { kind: 'test', times: { $array: 0 }, coordinates: { x: { $array: 1 } }, bodies: { b: { position: { $array: 2 }, quaternion: [] } }, solver: { status: 'succeeded' } };
  const m = unpackMotion(pack(motion, [
    { values: times, dtype: 'f8', shape: [3] }, { values: [1 / 3, 0, -1e-9], dtype: 'f8', shape: [3] }, { values: position, dtype: 'f4', shape: [3, 3] }]));
  assert.deepEqual(m.times, times);
  assert.deepEqual(m.coordinates.x, [1 / 3, 0, -1e-9]);
  assert.equal(m.bodies.b.position.length, 3);
  m.bodies.b.position.forEach((row, i) => row.forEach((v, k) => assert.ok(Math.abs(v - position[i][k]) < 1e-7)));
  assert.ok(Array.isArray(m.bodies.b.position[0]));
  assert.deepEqual(m.bodies.b.quaternion, []);
  assert.deepEqual(m.solver, { status: 'succeeded' });
});

test('anything but a packed Motion is refused', () => {
  assert.throws(() => unpackMotion(new TextEncoder().encode('{"times": []}').buffer), /not a packed Motion/);
  assert.throws(() => unpackMotion(new ArrayBuffer(3)), /not a packed Motion/);
});

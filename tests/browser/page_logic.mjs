// Runs the page's own pure modules on inputs a Python test prepared, and prints their answers
// as JSON, so tests/browser/test_frontend_logic.py can compare them with the server's code.
//   node page_logic.mjs unpack MOTION.packed          -> the Motion the page reads
//   node page_logic.mjs poses MODEL.json SAMPLES.json -> [{body: {position, quaternion}}] per q
import { readFileSync } from 'node:fs';
import { unpackMotion } from '../../frontend/src/packed.js';
import { bodyPoses, coordinateNames } from '../../frontend/src/kinematics.js';

const [command, ...files] = process.argv.slice(2);
if (command === 'unpack') {
  const bytes = readFileSync(files[0]);
  process.stdout.write(JSON.stringify(unpackMotion(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length))));
} else if (command === 'poses') {
  const model = JSON.parse(readFileSync(files[0], 'utf8'));
  const samples = JSON.parse(readFileSync(files[1], 'utf8'));
  const names = coordinateNames(model);
  process.stdout.write(JSON.stringify({ names, poses: samples.map((q) => bodyPoses(model, Object.fromEntries(names.map((n, i) => [n, q[i]])))) }));
} else {
  process.stderr.write(`unknown command ${command}\n`);
  process.exit(2);
}

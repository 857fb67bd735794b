// Validates a .gltf or .glb with the Khronos glTF validator and prints its report as JSON.
// Usage: node tests/validate_gltf.mjs FILE  (run by tests/unit/motion/test_export_gltf.py)

import { readFile } from 'node:fs/promises';
import validator from 'gltf-validator';

const [file] = process.argv.slice(2);
if (!file) {
  console.error('usage: node tests/validate_gltf.mjs FILE.gltf|FILE.glb');
  process.exit(2);
}
const bytes = new Uint8Array(await readFile(file));
// Everything physanim writes is self-contained: an external resource asked for is a defect, said as one.
const report = await validator.validateBytes(bytes, {
  uri: file,
  maxIssues: 0, // every issue
  externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not expected`)),
});
console.log(JSON.stringify(report));

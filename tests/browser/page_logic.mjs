// Runs the page's own pure modules on inputs a Python test prepared, and prints their answers
// as JSON, so tests/browser/test_frontend_logic.py can compare them with the server's code.
//   node page_logic.mjs unpack MOTION.packed          -> the Motion the page reads
//   node page_logic.mjs poses MODEL.json SAMPLES.json -> [{body: {position, quaternion}}] per q
//   node page_logic.mjs curves SCHEMA.json SPEC.json  -> the curve editor's series of the spec, and per
//                                                        series the spec a point moved, added, deleted makes
//   node page_logic.mjs constraints SCHEMA.json SPEC.json MOTION.json -> the constraints the panel places
//   node page_logic.mjs sliders SCHEMA.json            -> the sliders the page puts over the scene
import { readFileSync } from 'node:fs';
import { unpackMotion } from '../../frontend/src/packed.js';
import { bodyPoses, coordinateNames } from '../../frontend/src/kinematics.js';
import { addEdit, declaredSeries, deleteEdit, moveEdit, seriesPoints } from '../../frontend/src/curveedit.js';
import { setPath } from '../../frontend/src/specpath.js';
import { formModel } from '../../frontend/src/schemaform.js';
import { sceneSliders } from '../../frontend/src/sceneslider.js';
import { constraintSchema, obstacleConstraint, pointConstraint, poseConstraint } from '../../frontend/src/constraintedit.js';

const [command, ...files] = process.argv.slice(2);
if (command === 'unpack') {
  const bytes = readFileSync(files[0]);
  process.stdout.write(JSON.stringify(unpackMotion(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length))));
} else if (command === 'poses') {
  const model = JSON.parse(readFileSync(files[0], 'utf8'));
  const samples = JSON.parse(readFileSync(files[1], 'utf8'));
  const names = coordinateNames(model);
  process.stdout.write(JSON.stringify({ names, poses: samples.map((q) => bodyPoses(model, Object.fromEntries(names.map((n, i) => [n, q[i]])))) }));
} else if (command === 'constraints') {
  const [schema, spec, motion] = files.map((f) => JSON.parse(readFileSync(f, 'utf8')));
  const shapes = constraintSchema(formModel(schema));
  const [body] = Object.keys(motion.bodies);
  process.stdout.write(JSON.stringify({
    pose: poseConstraint(shapes, { spec, motion, time: 0.52 }),
    point: pointConstraint(shapes, { spec, motion, time: 0.52, body, offset: [0.01, -0.02, 0.03], world: [0.1, 0.2, 0.3] }),
    obstacle: obstacleConstraint(shapes, { spec, x: 0.4 }),
  }));
} else if (command === 'curves') {
  const [schema, spec] = files.map((f) => JSON.parse(readFileSync(f, 'utf8')));
  const all = declaredSeries(schema, spec);
  const applied = (edit) => edit && Object.entries(edit.values).reduce((s, [path, v]) => setPath(s, path, v), spec);
  process.stdout.write(JSON.stringify(all.map((s) => {
    const points = seriesPoints(spec, s);
    const mid = Math.floor(points.length / 2);
    const between = (points[mid - 1].time + points[mid].time) / 2;
    return {
      label: s.label, motion: s.motion, points,
      moved: applied(moveEdit(spec, s, mid, { time: points[mid].time + 0.05, value: points[mid].value + 0.25 })),
      added: applied(addEdit(spec, s, { time: between, value: 0.5 }, all)),
      deleted: applied(deleteEdit(spec, s, mid, all)),
    };
  })));
} else if (command === 'sliders') {
  process.stdout.write(JSON.stringify(sceneSliders(formModel(JSON.parse(readFileSync(files[0], 'utf8'))))));
} else {
  process.stderr.write(`unknown command ${command}\n`);
  process.exit(2);
}

// Wires the areas of the screen together through the bus, owns the current spec and the
// command stack, and exposes a small hook on window for tests and the console. How a job is
// solved, reopened and compared is session.js; the keys are keys.js.

import { Vector3 } from 'three';
import { createBus } from './bus.js';
import { createCommandStack, replaceSpec, setSpecFields } from './commands.js';
import { createViewport } from './viewport.js';
import { createHandles } from './handles.js';
import { createTimeline } from './timeline.js';
import { createPlots } from './plots.js';
import { createJobsPanel } from './jobs.js';
import { createHistory } from './history.js';
import { createTaskPanel } from './taskpanel.js';
import { createPosePanel } from './posepanel.js';
import { createConstraintPanel } from './constraintpanel.js';
import { createGui } from './gui.js';
import { RESULT_FORMATS, createExporters } from './exporters.js';
import { createSession } from './session.js';
import { api } from './api.js';
import { createGraphView } from './graphview.js';
import { createNetworkView } from './networkview.js';
import { createSkin } from './skin.js';
import { switchMarks } from './graphlayout.js';
import { keyframeEdit, keyframeName } from './controlpoints.js';
import { hasField } from './schemaform.js';
import { seamMarks } from './composed.js';
import { violationMarks } from './checks.js';
import { createGhostView } from './ghostview.js';
import { createKeys } from './keys.js';
import { createSceneSliders } from './sceneslider.js';
import { createSideTabs } from './sidetabs.js';
import { createSolvePause, sameMachine } from './solvepause.js';
import { createIterateView } from './iterates.js';

performance.mark('physanim-modules-loaded'); // every module fetched and evaluated (bench/studio_bench.py)
const bus = createBus();
const settings = {
  timeScale: 1, loop: true, shadows: true, grid: true, trails: true, arrows: true, compare: 'off', warmStart: true, ghosts: {},
  follow: false, pauseWhileSolving: sameMachine(location.hostname),
};
const commands = createCommandStack();
const $ = (id) => document.getElementById(id);

const viewport = createViewport($('viewport'));
const session = createSession({ bus, commands, settings, viewport });
const { state, store } = session;
const edit = (values, label) => commands.execute(setSpecFields(store, values, label));

const handles = createHandles({ viewport, bus, getSpec: () => state.spec, commit: edit });
// The numbers the server marks as scene sliders (`x-scene`: the jump's base mass and torque scales), over the view.
const sceneSliders = createSceneSliders($('viewport'), { onCommit: edit });
const showSceneSliders = () => sceneSliders.update(state.spec, session.formOf(state.spec.kind));
bus.on('spec-changed', showSceneSliders);
bus.on('motion', showSceneSliders);
// A dropped control point: one command adding (or moving) the keyframe at its time, in a spec
// with constraints of its own (a spacetime spec; a transition's control points are only shown).
const canKeyframe = () => state.motion?.kind === state.spec.kind && hasField(session.schemaOf(state.spec.kind), 'constraints');
function dropControlPoint({ coordinate, time, value }) {
  if (!canKeyframe()) return;
  const end = state.motion?.times?.at(-1) ?? 0;
  const { constraints, added } = keyframeEdit(state.spec.constraints, { coordinate, time, value, end });
  edit({ constraints }, `${added ? 'add' : 'move'} ${keyframeName(coordinate, time)}`);
}
const windows = { onWindow: (w) => session.setWindow(w), canWindow: () => session.canWindow() };
const timeline = createTimeline($('timeline'), { bus, viewport, settings, onPhaseEdit: edit, onWindow: windows.onWindow, onWindowSolve: () => session.solveWindow() });
const plots = createPlots($('plots'), {
  bus, settings, ...windows, onKeyframe: dropControlPoint, canKeyframe, onSeek: (t) => { timeline.pause(); timeline.setTime(t); },
  // the curve editor: a point of a declared series moved, added or deleted is one command
  getSpec: () => state.spec, schemaOf: (kind) => session.schemaOf(kind), onCurveEdit: ({ values, label }) => edit(values, label),
});
const sideTabs = createSideTabs(document.querySelector('.side'), { bus });
const jobs = createJobsPanel($('jobs'), $('results'), { bus, onSolve: () => session.solveFromPanel(), onHold: (on) => session.setHold(on) });
const jobHistory = createHistory($('history'), { bus, onOpen: (r) => session.open(r), onCompare: (a, b) => session.compareTwo(a, b) });
const task = createTaskPanel($('task'), {
  onKind: (kind) => session.switchKind(kind),
  onModel: (name) => edit({ model: name }, `model ${name}`),
  onEdit: edit,
  onSolve: () => session.solveFromPanel(),
  defaultSpec: () => session.defaultFor(state.spec.kind),
  loadCoordinates: (name) => api.coordinates(name),
  loadPresets: () => api.graphs(),
});
// A control graph's picture; its edits replace the spec (a preset's name becomes its data).
const graphView = createGraphView($('graph'), {
  bus, getSpec: () => state.spec, commit: (spec, label) => commands.execute(replaceSpec(store, spec, label)),
  getSchema: () => session.schemaOf('control_graph'),
});
// A sensor-actuator network's picture; an edit makes the spec run the network with that number changed.
const networkView = createNetworkView($('network'), {
  bus, getSpec: () => state.spec, commit: (spec, label) => commands.execute(replaceSpec(store, spec, label)),
});
const poses = createPosePanel($('poses'), { bus, viewport, onCommit: edit });
// A spec's constraint list (spacetime): listed, selected, removed, and new ones placed in the scene.
const constraints = createConstraintPanel($('constraints'), {
  bus, viewport, handles, poses, getSpec: () => state.spec, getMotion: () => state.motion, getTime: () => state.time,
  formOf: (kind) => session.formOf(kind), commit: (list, label) => edit({ constraints: list }, label),
  seek: (t) => { timeline.pause(); timeline.setTime(t); }, pause: () => timeline.pause(),
});
const exporters = createExporters({ viewport, getMotion: () => state.motion, getJobId: () => state.motionJobId });
const failed = (what) => (err) => jobs.showError({ code: 'export', message: `${what}: ${err.message}` });
const gui = createGui($('gui'), {
  settings,
  exportFormats: RESULT_FORMATS,
  actions: {
    stepBack: () => timeline.step(-1),
    stepForward: () => timeline.step(1),
    frame: () => viewport.reframe(),
    setFollow: (on) => viewport.setFollow(on),
    settingsChanged: () => bus.emit('settings', settings),
    setShadows: (on) => viewport.setShadows(on),
    setGrid: (on) => viewport.setGrid(on),
    setTrails: (on) => viewport.setTrails(on),
    setArrows: (on) => viewport.setArrows(on),
    setCompare: () => session.showCompare(),
    setTrailBodies: (names) => viewport.setTrailBodies(names),
    setGhosts: () => bus.emit('ghosts', settings.ghosts),
    undo: () => commands.undo(),
    redo: () => commands.redo(),
    exportResult: (format) => exporters.result(format).catch(failed(`${RESULT_FORMATS[format]} export`)),
    exportJson: () => exporters.json().catch(failed('JSON export')),
    screenshot: () => exporters.screenshot().catch(failed('screenshot')),
  },
});
session.attach({ jobs, task, timeline, handles, poses, history: jobHistory });
createSolvePause({ bus, timeline, enabled: () => settings.pauseWhileSolving });
$('view-options').innerHTML = `<div class="panel-title">View</div><div class="key-hint">space play/pause · <kbd>,</kbd> <kbd>.</kbd> step · <kbd>F</kbd> frame · <kbd>G</kbd> follow · <kbd>?</kbd> all keys</div>`;

bus.on('error', (e) => jobs.showError(e));
bus.on('settings', () => gui.refresh());
bus.on('motion', ({ motion }) => {
  const names = Object.keys(motion.bodies ?? {});
  gui.setTrailBodies(names, viewport.trailBodies);
  gui.setGhosts(motion.ghosts ?? []);
  // a control graph's transitions, a composed motion's seams, the instants of violated constraints
  timeline.setMarks([...switchMarks(motion.graph), ...seamMarks(motion.seams), ...violationMarks(motion.violated_constraints)]);
});
const ghosts = createGhostView({ bus, viewport, settings });
const iterates = createIterateView({ bus, viewport, api, state }); // a running solve's iterates, drawn live
bus.on('time', (t) => { state.time = t; viewport.seek(t); });
const skin = createSkin({ bus, viewport }); // after the seek above: it reads the nodes the player moved
bus.on('playing', (p) => { state.playing = p; });
// A kind picked that has no result yet: the last motion's plots and timeline greyed, its graph or
// network hidden (their views show themselves again with the next motion that carries one).
let stale = false;
bus.on('stale', (on) => {
  stale = on;
  $('plots').classList.toggle('stale', on);
  $('timeline').classList.toggle('stale', on);
  if (on) { $('graph').hidden = true; $('network').hidden = true; }
});

const keys = createKeys({
  overlay: $('keys-overlay'),
  button: document.querySelector('[data-act=keys]'),
  busy: () => handles.dragging || timeline.phaseStrip.dragging || plots.coordinates.marks.dragging || plots.curves.marks.dragging,
  actions: {
    toggle: () => { if (!stale) timeline.toggle(); }, // nothing of the spec's kind to play
    step: (n) => timeline.step(n),
    frame: () => viewport.reframe(),
    follow: () => { settings.follow = !settings.follow; viewport.setFollow(settings.follow); gui.refresh(); },
    undo: () => commands.undo(),
    redo: () => commands.redo(),
  },
});

session.start();

// A small hook for tests and the console. Screen points are CSS pixels in page coordinates.
window.physanim = {
  state, bus, commands, settings, viewport, session, jobHistory, graphView, networkView, skin, ghosts, plots, keys, sideTabs, timeline, iterates, constraints, poses,
  project: (xyz) => viewport.project(xyz),
  gizmoArrow: (axis = 'X') => { const w = handles.gizmoArrowWorld(axis); return w && viewport.project(w); },
  handlePositions: () => handles.positions(),
  handlesMissed: () => handles.missed(),
  selectHandle: (name) => handles.select(name),
  bodyPosition: (name) => viewport.bodies?.children.find((o) => o.userData.body === name)?.getWorldPosition(new Vector3()).toArray() ?? null,
  solve: () => session.solveFromPanel(),
  play: () => timeline.play(),
  pause: () => timeline.pause(),
  seek: (t) => { timeline.pause(); timeline.setTime(t); },
  exports: exporters,
};
state.ready = true;
performance.mark('physanim-interactive');

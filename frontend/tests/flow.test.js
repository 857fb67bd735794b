// The studio's flow, its pure parts: which finished job answers a spec (undo, redo and picking a kind
// reopen it), the keys' typing test, pausing playback while this machine solves, the verdict sentence.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createSpecAnswers, latestResultOf, specKey } from '../src/specanswers.js';
import { isTyping, SHORTCUTS } from '../src/keys.js';
import { createSolvePause, sameMachine } from '../src/solvepause.js';
import { createBus } from '../src/bus.js';
import { validityFigure, verdict } from '../src/jobs.js';

test('a spec key ignores key order, warm_start and window, and nothing else', () => {
  const a = { kind: 'particle', end: 1, model: { name: 'm', size: [1, 2] } };
  const b = { model: { size: [1, 2], name: 'm' }, end: 1, kind: 'particle', warm_start: 'job1', window: { t0: 0, t1: 1 } };
  assert.equal(specKey(a), specKey(b));
  assert.notEqual(specKey(a), specKey({ ...a, end: 1.4 }));
  assert.notEqual(specKey(a), specKey({ ...a, model: { name: 'm', size: [2, 1] } }));
  assert.equal(specKey({ ...a, extra: undefined }), specKey(a));
});

test('answers: the newest job for a spec wins, forgetting a job drops it, the map is bounded', () => {
  const answers = createSpecAnswers({ limit: 3 });
  const s1 = { kind: 'p', end: 1 };
  answers.record(s1, 'j1');
  answers.record({ kind: 'p', end: 2 }, 'j2');
  assert.equal(answers.lookup({ end: 1, kind: 'p', warm_start: 'j2' }), 'j1');
  answers.record(s1, 'j3');
  assert.equal(answers.lookup(s1), 'j3');
  answers.forget('j3');
  assert.equal(answers.lookup(s1), null);
  for (let i = 0; i < 5; i += 1) answers.record({ kind: 'p', end: 10 + i }, `k${i}`);
  assert.equal(answers.size, 3);
  assert.equal(answers.lookup({ kind: 'p', end: 10 }), null);
  assert.equal(answers.lookup({ kind: 'p', end: 14 }), 'k4');
});

test('the last result of a kind is the newest job of it with a motion and a spec', () => {
  const jobs = [
    { id: 'a', kind: 'jump', status: 'running', spec: {} },
    { id: 'b', kind: 'jump', status: 'failed', spec: {} },
    { id: 'c', kind: 'simulate', status: 'succeeded', spec: {} },
    { id: 'd', kind: 'jump', status: 'infeasible', spec: { kind: 'jump' } },
    { id: 'e', kind: 'jump', status: 'succeeded', spec: {} },
  ];
  assert.equal(latestResultOf(jobs, 'jump').id, 'd');
  assert.equal(latestResultOf(jobs, 'fish'), null);
  assert.equal(latestResultOf(undefined, 'jump'), null);
});

test('typing is text and number fields, text areas, lists; not buttons, checkboxes or sliders', () => {
  const el = (tagName, type) => ({ tagName, type });
  for (const t of [el('TEXTAREA'), el('INPUT', 'text'), el('INPUT', 'number'), el('INPUT', ''), el('SELECT'), { tagName: 'DIV', isContentEditable: true }]) assert.equal(isTyping(t), true, JSON.stringify(t));
  for (const t of [el('BUTTON'), el('INPUT', 'checkbox'), el('INPUT', 'range'), el('DIV'), null, document()]) assert.equal(isTyping(t), false, JSON.stringify(t));
  assert.ok(SHORTCUTS.some((s) => s.keys.includes('?')) && SHORTCUTS.some((s) => s.keys.includes('Space')));
  function document() { return { nodeType: 9 }; }
});

test('this machine is a loopback address', () => {
  for (const h of ['localhost', '127.0.0.1', '127.1.2.3', '[::1]', '::1', 'studio.localhost']) assert.equal(sameMachine(h), true, h);
  for (const h of ['example.org', '10.0.0.2', '128.0.0.1', '']) assert.equal(sameMachine(h), false, h);
});

function player(bus) {
  const t = { playing: false, play() { t.playing = true; bus.emit('playing', true); }, pause() { t.playing = false; bus.emit('playing', false); } };
  return t;
}

test('a solve pauses playback; a failed one resumes it, one with a motion leaves that to the motion', () => {
  const bus = createBus();
  const timeline = player(bus);
  createSolvePause({ bus, timeline, enabled: () => true });
  timeline.play();
  bus.emit('job', { id: null, status: 'submitting' });
  assert.equal(timeline.playing, false);
  bus.emit('job', { id: 'j', status: 'running' });
  bus.emit('job', { id: 'j', status: 'failed' });
  assert.equal(timeline.playing, true, 'nothing new to show: what was paused plays again');
  bus.emit('job', { id: null, status: 'submitting' });
  bus.emit('job', { id: 'k', status: 'succeeded' });
  assert.equal(timeline.playing, false, 'the new motion starts playback itself');
});

test('play pressed during a solve plays; nothing pauses when disabled or when it was not playing', () => {
  const bus = createBus();
  const timeline = player(bus);
  let on = true;
  createSolvePause({ bus, timeline, enabled: () => on });
  timeline.play();
  bus.emit('job', { id: null, status: 'submitting' });
  timeline.play(); // the person
  bus.emit('job', { id: 'j', status: 'running' });
  assert.equal(timeline.playing, true);
  bus.emit('job', { id: 'j', status: 'cancelled' });
  assert.equal(timeline.playing, true);
  on = false;
  bus.emit('job', { id: null, status: 'submitting' });
  assert.equal(timeline.playing, true);
  bus.emit('job', { id: 'k', status: 'rejected' });
  on = true;
  timeline.pause();
  bus.emit('job', { id: null, status: 'submitting' });
  bus.emit('job', { id: 'm', status: 'failed' });
  assert.equal(timeline.playing, false, 'it was not playing: a failure does not start it');
});

test('the verdict is one sentence by the solver status', () => {
  assert.match(verdict({ solver: { status: 'succeeded', iterations: 12, wall_time_s: 0.5, constraint_violation: 1e-9 } }), /^Solved in 12 iterations \(0\.5 s\), largest constraint violation 1\.00e-9\.$/);
  const inf = verdict({ solver: { status: 'infeasible', iterations: 3 }, violated_constraints: [{ name: 'a' }, { name: 'b' }] });
  assert.match(inf, /^Not every constraint could be met in 3 iterations: 2 violated/);
  assert.match(verdict({ solver: { status: 'failed' } }), /^The solver ended failed\.$/);
  assert.match(verdict({}), /ended unknown/);
  assert.equal(verdict({ solver: { status: 'succeeded', return_status: 'completed 6000 steps', iterations: 6000, wall_time_s: 0.25 } }), 'Done: completed 6000 steps (0.25 s).');
});

test('a validity figure reads its unit from the end of its name', () => {
  assert.deepEqual(validityFigure('resimulated_end_error_m'), { label: 'resimulated end error', unit: 'm' });
  assert.deepEqual(validityFigure('mean_speed_m_s'), { label: 'mean speed', unit: 'm/s' });
  assert.deepEqual(validityFigure('yaw_rate_rad_s'), { label: 'yaw rate', unit: 'rad/s' });
  assert.deepEqual(validityFigure('touchdowns_per_s'), { label: 'touchdowns', unit: '/s' });
  assert.deepEqual(validityFigure('fall_time_s'), { label: 'fall time', unit: 's' });
  assert.deepEqual(validityFigure('max_water_power_w'), { label: 'max water power', unit: 'W' });
  assert.deepEqual(validityFigure('resimulation_defect'), { label: 'resimulation defect', unit: '' });
});

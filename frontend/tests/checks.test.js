// The server's validity checks as the page says them: rows with unit, limit and verdict, the verdict's
// tail for a succeeded motion that fails one, and violated constraints as timeline marks.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { failedSentence, failedChecks, limitText, rowClass, validityRows, violationMarks, warnedChecks, violatedHandles } from '../src/checks.js';
import { verdict } from '../src/jobs.js';

const failing = {
  figure: 'resimulated_end_error_m', label: 'resimulated end error', value: 0.27, unit: 'm', limit: 0.05,
  bad: 'above', passed: false, meaning: 'misses the end',
};
const motion = (checks) => ({
  solver: { status: 'succeeded', iterations: 23, wall_time_s: 0.41, constraint_violation: 1e-9 },
  validity: { resimulated_end_error_m: 0.27, dynamics_residual_N: 1e-12, old_m_s: 2 },
  checks,
});

test('rows take the server\'s unit and verdict, and guess the unit only without a check', () => {
  const rows = validityRows(motion([failing, { figure: 'dynamics_residual_N', label: 'dynamics residual', value: 1e-12, unit: 'N', limit: 1e-6, bad: 'above', passed: true, meaning: '' }]));
  assert.deepEqual(rows.map((r) => [r.figure, r.unit, r.passed]), [
    ['resimulated_end_error_m', 'm', false], ['dynamics_residual_N', 'N', true], ['old_m_s', 'm/s', null]]);
  assert.equal(limitText(rows[0]), '≤ 0.05 m');
  assert.equal(limitText({ limit: 1, bad: 'below', unit: '' }), '≥ 1');
  assert.equal(limitText(rows[2]), '');
});

test('a succeeded motion that fails a check says so in its verdict', () => {
  assert.equal(verdict(motion([failing])),
    'Solved in 23 iterations (0.41 s), but 1 check failed: resimulated end error 0.27 m is over its 0.05 m limit.');
  assert.match(verdict(motion([])), /^Solved in 23 iterations \(0\.41 s\), largest constraint violation 1\.00e-9\.$/);
  const sim = { ...motion([{ ...failing, figure: 'arrived', label: 'arrived', value: 0, unit: '', limit: 1, bad: 'below' }]), validity: { arrived: 0 }, solver: { status: 'succeeded', return_status: 'completed 10 steps', wall_time_s: 0.25 } };
  assert.equal(verdict(sim), 'Done: completed 10 steps (0.25 s), but 1 check failed: arrived 0 is under its 1 limit.');
  const three = [failing, failing, failing];
  assert.match(failedSentence(three), /^3 checks failed: .*; and 1 more \(Results tab\)\.$/);
  assert.equal(failedChecks(motion([])).length, 0);
});

test('a check past a warning\'s limit is amber and said as a warning, and a failure outweighs it', () => {
  const warning = { ...failing, figure: 'resimulated_motion_end_error_m', label: 'resimulated motion end error', severity: 'warn' };
  const m = { ...motion([warning]), validity: { resimulated_motion_end_error_m: 0.27 } };
  assert.equal(failedChecks(m).length, 0);
  assert.equal(warnedChecks(m).length, 1);
  assert.equal(rowClass(validityRows(m)[0]), 'check-warn');
  assert.equal(rowClass({ ...failing, severity: 'fail' }), 'check-fail');
  assert.equal(verdict(m),
    'Solved in 23 iterations (0.41 s), with 1 warning: resimulated motion end error 0.27 m is over its 0.05 m limit.');
  const both = { ...motion([failing, warning]), validity: { resimulated_end_error_m: 0.27, resimulated_motion_end_error_m: 0.27 } };
  assert.match(verdict(both), /, but 1 check failed: resimulated end error/);
});

test('violated constraints with a time become red marks, one per instant', () => {
  const marks = violationMarks([{ name: 'C x', time: 0.5, size: 1.0 }, { name: 'D x', time: 0.5, size: 2e-4 },
    { name: 'B x', time: 1.0, size: 1.85 }, { name: 'whole', time: null, size: 3 }]);
  assert.deepEqual(marks.map((m) => [m.time, m.kind]), [[0.5, 'violation'], [1.0, 'violation']]);
  assert.match(marks[0].title, /C x by 1, D x by 2\.00e-4/);
  assert.equal(marks[1].label, 'B x by 1.85');
});

test("a handle whose constraint the result violates is named with what it missed, by how much and when", () => {
  const handles = [{ name: 'tip_up_1', label: 'tip_up' }, { name: 'com_2', label: 'com' }, { name: 'tip_3', label: 'tip' }];
  const violated = [{ name: 'tip_up y', time: 1.0, size: 2.0 }, { name: 'tip_up x', time: 1.0, size: 0.5 }, { name: 'weak[3] bounds', time: null, size: 1 }];
  const missed = violatedHandles(handles, violated);
  assert.deepEqual([...missed.keys()], ['tip_up_1']); // not 'tip', whose label only begins the same letters
  assert.equal(missed.get('tip_up_1'), 'missed: tip_up y by 2 at t = 1.000 s, tip_up x by 0.5 at t = 1.000 s');
  assert.equal(violatedHandles(handles, []).size, 0);
});

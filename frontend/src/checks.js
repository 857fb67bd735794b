// What the page says of a motion's physical consistency: its validity figures as the server judged
// them (`motion.checks`: unit, limit, which side is bad, passed; motion/checks.py declares them) and
// its violated constraints as marks on the timeline. Pure. A figure the server sent no check for (a
// motion stored before checks existed) gets the unit its name ends in, and no verdict.

export const VIOLATION_COLOR = '#ff4d4f';

const num = (v, digits = 4) => (v == null || !Number.isFinite(v) ? '–' : Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(2) : Number(v.toPrecision(digits)).toString());

// A validity figure's name says its unit at its end (docs/studio.md): "resimulated_end_error_m" is
// "resimulated end error" in m. Longest suffix first, so "_m_s" is a speed, not a length.
const UNITS = [
  ['_rad_s', 'rad/s'], ['_m_s', 'm/s'], ['_per_s', '/s'], ['_m', 'm'], ['_s', 's'], ['_rad', 'rad'],
  ['_deg', '°'], ['_n', 'N'], ['_j', 'J'], ['_w', 'W'], ['_kg', 'kg'], ['_pct', '%'],
];
export function validityFigure(key) {
  const name = String(key);
  const [suffix, unit] = UNITS.find(([s]) => name.toLowerCase().endsWith(s)) ?? ['', ''];
  return { label: name.slice(0, name.length - suffix.length).replace(/_/g, ' '), unit };
}

const withUnit = (v, unit) => `${num(v)}${unit ? ` ${unit}` : ''}`;

// Each validity figure as a row: {figure, label, value, unit, limit, bad, passed, meaning}, in the
// motion's order; passed is null where the server has no limit (or sent no check).
export function validityRows(motion) {
  const checks = new Map((motion?.checks ?? []).map((c) => [c.figure, c]));
  return Object.entries(motion?.validity ?? {}).map(([figure, value]) => {
    const c = checks.get(figure);
    if (c) return { ...c, value };
    return { figure, value, ...validityFigure(figure), limit: null, bad: null, passed: null, meaning: '' };
  });
}

// "≤ 0.01 m": the side of the limit that passes.
export const limitText = (row) => (row.limit == null ? '' : `${row.bad === 'below' ? '≥' : '≤'} ${withUnit(row.limit, row.unit)}`);

// A row past its limit is a failure, or a warning where the server says its excess is expected in
// some settings (severity 'warn': its meaning says what to do; amber, not red).
const isWarning = (r) => r.passed === false && r.severity === 'warn';
export const failedChecks = (motion) => validityRows(motion).filter((r) => r.passed === false && !isWarning(r));
export const warnedChecks = (motion) => validityRows(motion).filter(isWarning);
export const rowClass = (r) => (r.passed === true ? 'check-pass' : isWarning(r) ? 'check-warn' : r.passed === false ? 'check-fail' : 'check-none');

// "resimulated end error 0.27 m is over its 0.05 m limit"
export function failureWords(row) {
  return `${row.label} ${withUnit(row.value, row.unit)} is ${row.bad === 'below' ? 'under' : 'over'} its ${withUnit(row.limit, row.unit)} limit`;
}

// The tail of a succeeded job's verdict: "1 check failed: ... limit." (the first two named).
export function failedSentence(failed) {
  if (!failed.length) return '';
  const named = failed.slice(0, 2).map(failureWords).join('; ');
  const more = failed.length > 2 ? `; and ${failed.length - 2} more (Results tab)` : '';
  return `${failed.length} check${failed.length === 1 ? '' : 's'} failed: ${named}${more}.`;
}

// The tail of a succeeded job's verdict for warnings only: "1 warning: ... limit."
export function warnedSentence(warned) {
  if (!warned.length) return '';
  return `${warned.length} warning${warned.length === 1 ? '' : 's'}: ${warned.slice(0, 2).map(failureWords).join('; ')}${warned.length > 2 ? `; and ${warned.length - 2} more (Results tab)` : ''}.`;
}

// Violated constraints with a time, as timeline marks (timeline.js): one red tick per instant, the
// names of every constraint violated there in its tooltip (a failed particle dates each row).
export function violationMarks(violated) {
  const byTime = new Map();
  for (const v of violated ?? []) {
    if (v?.time == null || !Number.isFinite(v.time)) continue;
    const key = v.time.toFixed(6);
    if (!byTime.has(key)) byTime.set(key, { time: v.time, names: [] });
    byTime.get(key).names.push(`${v.name} by ${num(v.size)}`);
  }
  return [...byTime.values()].map(({ time, names }) => ({
    time, label: names.length === 1 ? names[0] : `${names.length} violated`, kind: 'violation', color: VIOLATION_COLOR,
    title: `violated at t = ${time.toFixed(3)} s: ${names.join(', ')}`,
  }));
}

// The handles whose constraint the result violates: handle name -> "missed: tip_up y by 2 at t = 1.000 s".
// A violation is named by its constraint's label, then the row ("tip_up y"); a handle carries that label.
export function violatedHandles(handles, violated) {
  const out = new Map();
  for (const h of handles ?? []) {
    const label = h.label || h.name;
    const mine = (violated ?? []).filter((v) => v?.name === label || String(v?.name ?? '').startsWith(`${label} `));
    if (!mine.length) continue;
    const rows = mine.map((v) => `${v.name} by ${num(v.size)}${v.time == null ? '' : ` at t = ${v.time.toFixed(3)} s`}`);
    out.set(h.name, `missed: ${rows.join(', ')}`);
  }
  return out;
}

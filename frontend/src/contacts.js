// Contact forces of a Motion, as arrows: which series are contact forces, where each contact
// point is at every sample, and the force vector there. Pure (no three.js scene), so node's
// test runner checks it.
//
// Convention (shared with the backend): a force series named "contact:<point>:<component>" is
// the ground's force on that contact point, world frame (y up). Components: "normal" (y),
// "tangent_x", "tangent_z", or plain "x", "y", "z" ("fx" ... too). A point's world position comes
// from the Motion's `contacts` field ({point: {body, position: [[x, y, z], ...]}}) when it has
// one, else from the model's contact points (body-frame positions, as GET /api/models/{name}
// gives them) carried along by the body's sampled pose.

import { sampleIndex } from './playback.js';

export const CONTACT_PREFIX = 'contact:';
// Whether a force series is a contact force.
export function isContactSeries(name) {
  return name.startsWith(CONTACT_PREFIX);
}

// "normal" -> 1 (y), "tangent_x" -> 0, "z" -> 2; null for a component with no world axis.
export function componentAxis(component) {
  const c = component.toLowerCase();
  if (c === 'normal' || c === 'n') return 1;
  if (c === 'tangent' || c === 't') return 0; // planar figures: the one tangent is along x
  const m = /(?:^|_|f)([xyz])$/.exec(c);
  return m ? 'xyz'.indexOf(m[1]) : null;
}

// {point: [series name for x, for y, for z]} (null where a component is absent).
export function contactForceSeries(forces) {
  const out = {};
  for (const name of Object.keys(forces ?? {})) {
    if (!name.startsWith(CONTACT_PREFIX)) continue;
    const parts = name.slice(CONTACT_PREFIX.length).split(':');
    if (parts.length < 2) continue;
    const axis = componentAxis(parts.at(-1));
    if (axis === null) continue;
    const point = parts.slice(0, -1).join(':');
    (out[point] ??= [null, null, null])[axis] = name;
  }
  return out;
}

function rotate([w, x, y, z], [px, py, pz]) {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z): the unit quaternion's rotation
  const tx = 2 * (y * pz - z * py);
  const ty = 2 * (z * px - x * pz);
  const tz = 2 * (x * py - y * px);
  return [px + w * tx + (y * tz - z * ty), py + w * ty + (z * tx - x * tz), pz + w * tz + (x * ty - y * tx)];
}

// World positions of a body-frame point over the samples of its body's track.
export function carriedPoint(track, local) {
  return track.position.map((p, i) => {
    const q = track.quaternion?.[i] ?? [1, 0, 0, 0];
    const r = rotate(q, local);
    return [p[0] + r[0], p[1] + r[1], p[2] + r[2]];
  });
}

// Body-frame contact points of a full model ({bodies: [{name, contacts: [{name, position}]}]}).
export function modelContactPoints(model) {
  const out = {};
  for (const b of model?.bodies ?? []) for (const c of b.contacts ?? []) out[c.name] = { body: b.name, local: c.position };
  return out;
}

// The arrows a Motion can show: [{point, body, positions, force: [x[], y[], z[]]}], for the
// points that have both forces and positions; `missing` names those with forces only.
export function contactArrows(motion, modelDetail = null) {
  const local = modelContactPoints(modelDetail);
  const series = contactForceSeries(motion.forces);
  const arrows = [];
  const missing = [];
  for (const [point, names] of Object.entries(series)) {
    let positions = motion.contacts?.[point]?.position;
    let body = motion.contacts?.[point]?.body ?? local[point]?.body ?? null;
    if (!positions && local[point] && motion.bodies?.[local[point].body]) {
      positions = carriedPoint(motion.bodies[local[point].body], local[point].local);
      body = local[point].body;
    }
    if (!positions || positions.length === 0) { missing.push(point); continue; }
    arrows.push({ point, body, positions, force: names.map((n) => (n ? motion.forces[n] : null)) });
  }
  return { arrows, missing };
}

// Linear between samples; a series one shorter than times is read on the first times.
function at(times, values, i, a) {
  if (!values || values.length === 0) return 0;
  const j = Math.min(i, values.length - 1);
  const k = Math.min(i + 1, values.length - 1);
  return values[j] + a * (values[k] - values[j]);
}

// {origin, force} of one arrow at time t.
export function arrowAt(arrow, times, t) {
  const i = sampleIndex(times, t);
  const span = (times[i + 1] ?? times[i]) - times[i];
  const a = span > 0 ? Math.min(Math.max((t - times[i]) / span, 0), 1) : 0;
  const p0 = arrow.positions[Math.min(i, arrow.positions.length - 1)];
  const p1 = arrow.positions[Math.min(i + 1, arrow.positions.length - 1)];
  return {
    origin: [0, 1, 2].map((k) => p0[k] + a * (p1[k] - p0[k])),
    force: arrow.force.map((v) => at(times, v, i, a)),
  };
}

// The largest force magnitude over all arrows and samples (N), for a common length scale.
export function largestForce(arrows) {
  let big = 0;
  for (const { force } of arrows) {
    const n = Math.max(...force.map((v) => v?.length ?? 0));
    for (let i = 0; i < n; i++) big = Math.max(big, Math.hypot(force[0]?.[i] ?? 0, force[1]?.[i] ?? 0, force[2]?.[i] ?? 0));
  }
  return big;
}

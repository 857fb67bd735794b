// What a composed Motion (clip, transition, clip) carries beside its own series: `seams`, the
// instants where its parts meet, and `ghosts`, baselines over the same sample times (a
// cross-fade, an interpolation) that the page draws faint beside the result. Pure.

import { isContactSeries } from './contacts.js';

export const SEAM_COLOR = '#c79bff';

// Seams as timeline marks (timeline.js draws marks of kind 'seam' with their label shown).
export function seamMarks(seams) {
  return (seams ?? []).map((s) => ({
    time: s.time, label: s.label, kind: 'seam', color: SEAM_COLOR,
    title: `seam: ${s.label} at t = ${Number(s.time).toFixed(3)} s`,
  }));
}

// A ghost is shown unless its toggle (settings.ghosts[name]) was turned off.
export const ghostShown = (flags, name) => flags?.[name] !== false;

const ghostLabel = (g) => g.label || g.name;

// The shown ghosts' series for the plots, split like the motion's own:
// {forces, contacts, coordinates}, each [{of, label, values, rank}] where `of` is the series of
// the motion it shadows (for its colour) and `rank` the ghost's place (for its dash).
export function ghostSeries(motion, flags = {}) {
  const out = { forces: [], contacts: [], coordinates: [] };
  (motion?.ghosts ?? []).forEach((g, rank) => {
    if (!ghostShown(flags, g.name)) return;
    const add = (part, of, values) => out[part].push({ of, label: `${of} (${ghostLabel(g)})`, values, rank });
    for (const [n, v] of Object.entries(g.coordinates ?? {})) add('coordinates', n, v);
    for (const [n, v] of Object.entries(g.forces ?? {})) add(isContactSeries(n) ? 'contacts' : 'forces', n, v);
  });
  return out;
}

// A ghost as a Motion a layer can play: the motion's times and display model (only the bodies the
// ghost poses, so nothing stands still at the origin), the ghost's body tracks, no forces (no
// contact arrows).
export function ghostMotion(motion, ghost) {
  const posed = new Set(Object.keys(ghost.bodies ?? {}));
  return {
    kind: `ghost:${ghost.name}`,
    times: motion.times,
    coordinates: ghost.coordinates ?? {},
    forces: {},
    bodies: ghost.bodies ?? {},
    model: { ...motion.model, bodies: (motion.model?.bodies ?? []).filter((b) => posed.has(b.name)) },
  };
}

// Where a control graph's states and arrows go, which state is active at a time, and the
// transitions as marks on the time axis. Pure (no DOM), so node's test runner checks it.
//
// States sit on a circle, the first at the top, in the graph's order (clockwise): the presets
// are cycles (flight -> touchdown -> ... -> flight), which a circle draws without crossings.
// Every arrow bends to its left, so the two arrows of a two-way pair never lie on each other
// and the arrows of a cycle bow outwards, away from the chords across the middle.

import { sampleIndex } from './playback.js';

export const STATE_COLORS = ['#3b82c4', '#c4793b', '#3ba56a', '#a5497f', '#a59a3b', '#5e6fc4', '#3ba5a0', '#c44a4a'];
export const NODE_HEIGHT = 26;
const CHAR = 7;          // width of one character of a node's name (12 px system-ui, generous)
const LABEL_CHAR = 5.6;  // of an edge label (10 px monospace)
const GAP = 16;          // least space between two nodes' boxes
const LABEL_MAX = 24;    // characters of a condition drawn on its arrow; the whole one is its tooltip

export const nodeWidth = (name) => Math.max(56, CHAR * String(name).length + 18);

export function shortLabel(text, max = LABEL_MAX) {
  const s = String(text ?? '');
  return s.length <= max ? s : `${s.slice(0, max - 1)}…`;
}

// Boxes {x, y, w, h} (x, y: centre) overlap, or come closer than `gap`.
export function boxesOverlap(a, b, gap = 0) {
  return Math.abs(a.x - b.x) * 2 < a.w + b.w + 2 * gap && Math.abs(a.y - b.y) * 2 < a.h + b.h + 2 * gap;
}

function circle(names, radius) {
  const n = names.length;
  return names.map((name, i) => {
    const a = -Math.PI / 2 + (2 * Math.PI * i) / n;
    return { name, index: i, x: n === 1 ? 0 : radius * Math.cos(a), y: n === 1 ? 0 : radius * Math.sin(a), w: nodeWidth(name), h: NODE_HEIGHT };
  });
}

// Where the segment from a box's centre towards `to` leaves the box (plus `pad`).
function exitPoint(box, to, pad = 3) {
  const dx = to.x - box.x;
  const dy = to.y - box.y;
  const sx = dx === 0 ? Infinity : (box.w / 2 + pad) / Math.abs(dx);
  const sy = dy === 0 ? Infinity : (box.h / 2 + pad) / Math.abs(dy);
  const s = Math.min(sx, sy, 1);
  return { x: box.x + s * dx, y: box.y + s * dy };
}

const f = (v) => Number(v.toFixed(1));

function arrow(src, dst, rank) {
  const dx = dst.x - src.x;
  const dy = dst.y - src.y;
  const len = Math.hypot(dx, dy) || 1;
  const left = { x: dy / len, y: -dx / len }; // screen y points down: this is the arrow's left
  const bend = 0.16 * len + 26 * rank;
  const mid = { x: (src.x + dst.x) / 2, y: (src.y + dst.y) / 2 };
  const c = { x: mid.x + left.x * bend, y: mid.y + left.y * bend };
  const p0 = exitPoint(src, c);
  const p2 = exitPoint(dst, c, 5); // room for the arrowhead
  // The label sits beside the curve's middle, on the outside of the bend.
  // Where else it may go when that spot is taken (by a box or another label): further out, or
  // further along the curve towards either end.
  const at = (t) => ({
    x: (1 - t) ** 2 * p0.x + 2 * (1 - t) * t * c.x + t ** 2 * p2.x,
    y: (1 - t) ** 2 * p0.y + 2 * (1 - t) * t * c.y + t ** 2 * p2.y,
  });
  const spots = [];
  for (const out of [9, 17, 26]) {
    for (const t of [0.5, 0.38, 0.62, 0.28, 0.72]) {
      const p = at(t);
      spots.push({ x: p.x + left.x * out, y: p.y + left.y * out + 3 });
    }
  }
  return {
    d: `M${f(p0.x)},${f(p0.y)} Q${f(c.x)},${f(c.y)} ${f(p2.x)},${f(p2.y)}`,
    start: p0, end: p2,
    label: spots[0], spots,
  };
}

function selfLoop(node, centre, rank) {
  let ux = node.x - centre.x;
  let uy = node.y - centre.y;
  const n = Math.hypot(ux, uy);
  if (n < 1e-9) { ux = 0; uy = -1; } else { ux /= n; uy /= n; }
  const reach = 40 + 16 * rank;
  const side = { x: -uy, y: ux };
  const out = (k) => ({ x: node.x + ux * k, y: node.y + uy * k });
  const s = exitPoint(node, { x: out(50).x + side.x * 14, y: out(50).y + side.y * 14 });
  const e = exitPoint(node, { x: out(50).x - side.x * 14, y: out(50).y - side.y * 14 }, 5);
  const c1 = { x: out(reach).x + side.x * 30, y: out(reach).y + side.y * 30 };
  const c2 = { x: out(reach).x - side.x * 30, y: out(reach).y - side.y * 30 };
  const tip = out(Math.max(node.w, node.h) / 2 + reach * 0.8);
  const spots = [8, 16, 26, 38].map((k) => ({ x: tip.x + ux * k, y: tip.y + uy * k + 3 }));
  return {
    d: `M${f(s.x)},${f(s.y)} C${f(c1.x)},${f(c1.y)} ${f(c2.x)},${f(c2.y)} ${f(e.x)},${f(e.y)}`,
    start: s, end: e,
    label: spots[0], spots,
  };
}

// The box a label's text takes (x: its middle, y: its baseline), as boxesOverlap reads boxes.
export function labelBox(label) {
  return { x: label.x, y: label.y - 3, w: LABEL_CHAR * String(label.text ?? '').length, h: 14 };
}

// Each label at its first spot that no state's box and no label placed before it covers; when
// every spot of some label is covered, the number of labels left covered (the caller then
// spreads the states further apart).
function placeLabels(nodes, laid) {
  const placed = [];
  let covered = 0;
  for (const e of laid) {
    if (!e.d) continue;
    const free = (p) => {
      const box = labelBox({ ...p, text: e.label.text });
      return !nodes.some((n) => boxesOverlap(box, n, 2)) && !placed.some((b) => boxesOverlap(box, b, 1));
    };
    const spot = e.spots.find(free);
    if (!spot) covered += 1;
    e.label = { ...(spot ?? e.spots[0]), text: e.label.text };
    placed.push(labelBox(e.label));
  }
  return covered;
}

function arrows(nodes, edges) {
  const byName = new Map(nodes.map((n) => [n.name, n]));
  const centre = { x: 0, y: 0 };
  const seen = new Map(); // "a>b" -> arrows already drawn a -> b (the next bends further)
  return edges.map((e, index) => {
    const src = byName.get(e.source);
    const dst = byName.get(e.target);
    const key = `${e.source}>${e.target}`;
    const rank = seen.get(key) ?? 0;
    seen.set(key, rank + 1);
    const text = shortLabel(e.condition);
    if (!src || !dst) return { index, ...e, d: '', start: null, end: null, label: { x: 0, y: 0, text } };
    const geom = src === dst ? selfLoop(src, centre, rank) : arrow(src, dst, rank);
    return { index, source: e.source, target: e.target, condition: e.condition, ...geom, label: { ...geom.label, text } };
  });
}

// states: [name]; edges: [{source, target, condition}] (a Motion's `graph`). Returns nodes
// {name, index, x, y, w, h} (centres), edges {index, source, target, condition, d, start, end,
// label: {x, y, text}} and the viewBox [x, y, width, height] that holds all of it.
export function layoutGraph(states, edges = []) {
  const names = [...states];
  // The smallest circle on which no two boxes come closer than GAP (adjacent ones are the
  // closest, but a long name can reach further), at least big enough for arrows between them.
  let radius = 60;
  let nodes = circle(names, radius);
  const crowded = (ns) => ns.some((a, i) => ns.some((b, j) => j > i && boxesOverlap(a, b, GAP)));
  while (names.length > 1 && crowded(nodes) && radius < 2000) { radius += 5; nodes = circle(names, radius); }
  radius += 20; // air for the arrows' labels between neighbours
  // Then wider still while some arrow's label finds no spot clear of the boxes and the other
  // labels (a state or an arrow added to a graph moves every state, but keeps them legible).
  let laid;
  for (let tries = 0; ; tries += 1) {
    nodes = circle(names, radius);
    laid = arrows(nodes, edges);
    if (placeLabels(nodes, laid) === 0 || names.length < 2 || tries >= 12) break;
    radius += 12;
  }
  // Bounds: the boxes, the arrows' bends (their labels lie beyond them) and the labels' text.
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  const grow = (x, y) => { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); };
  for (const n of nodes) { grow(n.x - n.w / 2, n.y - n.h / 2); grow(n.x + n.w / 2, n.y + n.h / 2); }
  for (const e of laid) {
    if (!e.d) continue;
    const half = (LABEL_CHAR * e.label.text.length) / 2;
    grow(e.label.x - half, e.label.y - 10);
    grow(e.label.x + half, e.label.y + 4);
  }
  const pad = 8;
  for (const e of laid) delete e.spots;
  return {
    nodes, edges: laid, radius,
    viewBox: [f(x0 - pad), f(y0 - pad), f(x1 - x0 + 2 * pad), f(y1 - y0 + 2 * pad)],
  };
}

// The index (into graph.states) of the state active at time t: the state of the sample at or
// before t, as the playhead shows that sample.
export function activeStateAt(graph, times, t) {
  const idx = graph?.state_index;
  if (!idx?.length || !times?.length) return -1;
  return idx[Math.min(sampleIndex(times, t), idx.length - 1)];
}

// Every transition taken, as a mark on the timeline: its time, the state it enters (the label
// shown on hover) and that state's colour, as drawn in the graph.
export function switchMarks(graph) {
  if (!graph?.switches) return [];
  const index = new Map((graph.states ?? []).map((s, i) => [s, i]));
  return graph.switches.map((s) => ({
    time: s.time,
    label: s.target,
    title: `${s.time.toFixed(3)} s: ${s.source} → ${s.target}`,
    color: STATE_COLORS[(index.get(s.target) ?? 0) % STATE_COLORS.length],
  }));
}

// The control graph of a Motion (`motion.graph`, from a control_graph job): its states as
// boxes and its transitions as arrows labelled with their conditions, the active state lit as
// the playhead moves, and an editor for what was clicked: a state's laws (targets, gains, the
// parameters they name) or an arrow's condition. Every change is one command on the spec, as
// any other edit, so it is undone with Ctrl+Z and solved again; the server's refusal of it
// (a 422 naming a graph field) is said here in words as well as in the task form.

import { activeStateAt, layoutGraph, STATE_COLORS } from './graphlayout.js';
import {
  describeGraphError, editGraph, editParameter, edgeAddress, graphOf, lawFields, lawTitle, loadPreset,
  parametersIn, parameterValue, parseValue, statePath,
} from './graphedit.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const num = (v) => (Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(6))));

// getSpec: the current spec; commit(spec, label): replaces it by one command.
export function createGraphView(el, { bus, getSpec, commit, fetchFn = (...a) => fetch(...a) }) {
  el.hidden = true;
  el.innerHTML = `
    <div class="panel-title">Control graph <span class="hint">click a state or an arrow to edit it</span></div>
    <svg class="graph-svg" role="group" aria-label="control graph"></svg>
    <div class="graph-active muted" aria-live="off"></div>
    <div class="graph-errors" role="alert" hidden></div>
    <div class="graph-detail"></div>`;
  const svg = el.querySelector('.graph-svg');
  const activeLine = el.querySelector('.graph-active');
  const errorsBox = el.querySelector('.graph-errors');
  const detail = el.querySelector('.graph-detail');
  const presets = new Map(); // name -> GET /api/graphs/{name}
  let motion = null;
  let layout = null;
  let active = -1;
  let selected = null;       // {type: 'state', name} | {type: 'edge', index}
  let errors = [];           // the server's 422 entries about the graph or its parameters

  function draw() {
    const g = motion.graph;
    layout = layoutGraph(g.states, g.edges);
    svg.setAttribute('viewBox', layout.viewBox.join(' '));
    const edges = layout.edges.filter((e) => e.d).map((e) => `
      <g class="graph-edge${selected?.type === 'edge' && selected.index === e.index ? ' selected' : ''}" data-edge="${e.index}"
         tabindex="0" role="button" aria-label="transition ${esc(e.source)} to ${esc(e.target)}: ${esc(e.condition)}">
        <title>${esc(e.source)} → ${esc(e.target)} when ${esc(e.condition)}</title>
        <path class="edge-hit" d="${e.d}"/>
        <path class="edge-line" d="${e.d}" marker-end="url(#graph-arrowhead)"/>
        <text class="edge-label" x="${e.label.x}" y="${e.label.y}">${esc(e.label.text)}</text>
      </g>`).join('');
    const nodes = layout.nodes.map((n) => `
      <g class="graph-node${selected?.type === 'state' && selected.name === n.name ? ' selected' : ''}" data-state="${esc(n.name)}"
         tabindex="0" role="button" aria-label="state ${esc(n.name)}" style="--state-color:${STATE_COLORS[n.index % STATE_COLORS.length]}">
        <rect x="${n.x - n.w / 2}" y="${n.y - n.h / 2}" width="${n.w}" height="${n.h}" rx="${n.h / 2}"/>
        <text x="${n.x}" y="${n.y + 4}">${esc(n.name)}</text>
      </g>`).join('');
    svg.innerHTML = `<defs><marker id="graph-arrowhead" viewBox="0 0 10 10" refX="8" refY="5" markerWidth="7" markerHeight="7"
      orient="auto-start-reverse" markerUnits="userSpaceOnUse"><path d="M0,1 L9,5 L0,9 z"/></marker></defs>${edges}${nodes}`;
    active = -1;
  }

  // Only the state that changed is touched: this runs on every frame of playback.
  function showActive(t) {
    if (!motion) return;
    const i = activeStateAt(motion.graph, motion.times, t);
    if (i === active) return;
    svg.querySelector('.graph-node.active')?.classList.remove('active');
    active = i;
    const name = motion.graph.states[i];
    if (name === undefined) { el.dataset.active = ''; activeLine.textContent = ''; return; }
    svg.querySelector(`.graph-node[data-state="${CSS.escape(name)}"]`)?.classList.add('active');
    el.dataset.active = name;
    activeLine.textContent = `active: ${name}`;
  }

  // --- the editor ---------------------------------------------------------------------------
  async function graphData(spec) {
    if (typeof spec.graph === 'string') await loadPreset(spec.graph, presets, fetchFn);
    return graphOf(spec, presets);
  }

  const field = (attrs, label, value, note = null) => `
    <label class="graph-field${note === null ? ' wide' : ''}"><span>${esc(label)}</span>
      <input type="text" ${attrs} value="${esc(value)}" aria-label="${esc(label)}" spellcheck="false">
      ${note === null ? '' : `<span class="graph-note">${esc(note)}</span>`}</label>`;

  function stateEditor(spec, graph, name) {
    const base = statePath(graph, name);
    if (!base) return `<p class="muted">The spec's graph has no state ${esc(name)}.</p>`;
    const state = graph.states[Number(base.split('.')[1])];
    const used = new Set();
    const laws = state.laws.map((law, j) => {
      const rows = lawFields(law).map(({ key, value }) => {
        parametersIn(value, graph).forEach((p) => used.add(p));
        const p = typeof value === 'string' ? parameterValue(spec, graph, value) : undefined;
        const note = p !== undefined ? `= ${num(p)}` : typeof value === 'string' ? 'expression' : '';
        return field(`data-graph-path="${base}.laws.${j}.${key}"`, `${key}`, value, note);
      }).join('');
      return `<fieldset class="graph-law"><legend>${esc(lawTitle(law))}</legend>${rows}</fieldset>`;
    }).join('') || '<p class="muted">No laws: every joint is limp in this state.</p>';
    const params = [...used].map((p) => field(`data-parameter="${esc(p)}"`, p, num(parameterValue(spec, graph, p)),
      spec.parameters?.[p] !== undefined ? 'in the spec' : 'in the graph')).join('');
    return `<div class="graph-detail-title">state <b>${esc(name)}</b></div>${laws}
      ${params ? `<fieldset class="graph-params"><legend>parameters it uses</legend>${params}</fieldset>` : ''}`;
  }

  function edgeEditor(spec, graph, index) {
    const e = motion.graph.edges[index];
    const addr = edgeAddress(motion.graph.edges, index);
    const base = addr && statePath(graph, addr.state);
    const t = base && graph.states[Number(base.split('.')[1])].transitions[addr.transition];
    if (!t) return '<p class="muted">The spec\'s graph has no such transition.</p>';
    const sets = Object.entries(t.set ?? {}).map(([k, v]) => `${k} = ${v}`).join(', ');
    return `<div class="graph-detail-title">transition <b>${esc(e.source)}</b> → <b>${esc(t.to)}</b></div>
      ${field(`data-graph-path="${base}.transitions.${addr.transition}.condition" class="graph-condition"`, 'condition', t.condition)}
      ${sets ? `<div class="muted">sets ${esc(sets)}</div>` : ''}`;
  }

  let drawing = 0;
  async function showDetail() {
    const ticket = ++drawing;
    const spec = getSpec();
    if (!selected || !motion || spec.kind !== 'control_graph') { detail.innerHTML = ''; return; }
    let graph;
    try { graph = await graphData(spec); } catch (err) { detail.innerHTML = `<p class="field-error">${esc(err.message)}</p>`; return; }
    if (ticket !== drawing) return; // a later selection or spec won
    if (!graph) { detail.innerHTML = '<p class="muted">The spec has no graph to edit.</p>'; return; }
    const keep = document.activeElement && detail.contains(document.activeElement) ? document.activeElement.getAttribute('aria-label') : null;
    detail.innerHTML = selected.type === 'state' ? stateEditor(spec, graph, selected.name) : edgeEditor(spec, graph, selected.index);
    if (keep) detail.querySelector(`input[aria-label="${CSS.escape(keep)}"]`)?.focus();
    markInvalid();
  }

  function select(sel) {
    selected = sel;
    for (const g of svg.querySelectorAll('.selected')) g.classList.remove('selected');
    if (sel?.type === 'state') svg.querySelector(`.graph-node[data-state="${CSS.escape(sel.name)}"]`)?.classList.add('selected');
    if (sel?.type === 'edge') svg.querySelector(`.graph-edge[data-edge="${sel.index}"]`)?.classList.add('selected');
    showDetail();
  }

  async function commitInput(input) {
    const spec = getSpec();
    const value = parseValue(input.value);
    try {
      if (input.dataset.parameter) {
        const name = input.dataset.parameter;
        if (typeof value !== 'number') { showLocal(`${name}: a parameter is a number, not "${input.value}"`); return; }
        if (value === parameterValue(spec, await graphData(spec), name)) return;
        commit(editParameter(spec, name, value), `parameter ${name} = ${value}`);
        return;
      }
      const path = input.dataset.graphPath;
      if (value === null) { showLocal(`${input.getAttribute('aria-label')}: give a number or an expression`); return; }
      const graph = await graphData(spec);
      const before = path.split('.').reduce((v, k) => v?.[k], graph);
      if (value === before) return;
      const preset = typeof spec.graph === 'string' ? presets.get(spec.graph) : null;
      const [, i, ...rest] = path.split('.');
      commit(editGraph(spec, preset, path, value), `${graph.states[Number(i)].name} ${rest.join('.')} = ${value}`);
    } catch (err) {
      showLocal(err.message);
    }
  }

  // --- errors -------------------------------------------------------------------------------
  function showErrors(lines) {
    errorsBox.hidden = lines.length === 0;
    errorsBox.innerHTML = lines.length ? `<b>The server refused the graph:</b><ul>${lines.map((l) => `<li>${esc(l)}</li>`).join('')}</ul>` : '';
  }
  const showLocal = (message) => { errorsBox.hidden = false; errorsBox.innerHTML = `<b>Not sent:</b> ${esc(message)}`; };

  function fieldOf(d) {
    const loc = (d.loc ?? String(d.field ?? '').split('.')).map(String);
    const at = loc.indexOf('graph');
    if (at >= 0) return { path: loc.slice(at + 1).join('.') };
    if (loc[0] === 'parameters' && loc[1]) return { parameter: loc[1] };
    return null;
  }
  function markInvalid() {
    for (const input of detail.querySelectorAll('input')) {
      const bad = errors.some((d) => {
        const f = fieldOf(d);
        return f && (f.path ? f.path === input.dataset.graphPath : f.parameter === input.dataset.parameter);
      });
      if (bad) input.setAttribute('aria-invalid', 'true'); else input.removeAttribute('aria-invalid');
    }
  }

  // --- events -------------------------------------------------------------------------------
  svg.addEventListener('click', (e) => {
    const node = e.target.closest('.graph-node');
    const edge = e.target.closest('.graph-edge');
    if (node) select({ type: 'state', name: node.dataset.state });
    else if (edge) select({ type: 'edge', index: Number(edge.dataset.edge) });
  });
  svg.addEventListener('keydown', (e) => {
    if (e.key !== 'Enter' && e.key !== ' ') return;
    const g = e.target.closest('.graph-node, .graph-edge');
    if (!g) return;
    e.preventDefault();
    e.stopPropagation(); // space here opens the state; it is not the page's play / pause
    g.dispatchEvent(new MouseEvent('click', { bubbles: true }));
  });
  detail.addEventListener('change', (e) => { if (e.target.matches('input')) commitInput(e.target); });
  detail.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' && e.target.matches('input')) { e.preventDefault(); e.target.dispatchEvent(new Event('change', { bubbles: true })); }
  });

  bus.on('motion', ({ motion: m }) => {
    motion = m?.graph?.states?.length ? m : null;
    el.hidden = !motion;
    if (!motion) { svg.innerHTML = ''; detail.innerHTML = ''; selected = null; return; }
    if (selected?.type === 'state' && !motion.graph.states.includes(selected.name)) selected = null;
    if (selected?.type === 'edge' && !motion.graph.edges[selected.index]) selected = null;
    draw();
    showActive(m.times[0] ?? 0);
    showDetail();
  });
  bus.on('time', showActive);
  bus.on('spec-changed', ({ spec }) => {
    if (spec.kind !== 'control_graph') return;
    showDetail();
  });
  bus.on('spec-errors', (e) => {
    const graph = graphOf(getSpec(), presets);
    errors = (e?.detail ?? []).filter((d) => fieldOf(d));
    showErrors(errors.map((d) => describeGraphError(d, graph)).filter(Boolean));
    markInvalid();
  });

  return {
    select,
    get active() { return active; },
    get layout() { return layout; },
  };
}

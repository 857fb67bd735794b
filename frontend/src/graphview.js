// The control graph of a control_graph spec: its states as boxes and its transitions as arrows
// labelled with their conditions, the active state of the Motion lit as the playhead moves, and
// an editor for what was clicked: a state's laws (targets, gains, the joints they drive, the
// parameters they name), its name, its transitions out, or an arrow's condition. States,
// transitions and laws are added and removed here too (a law of a type the server's schema
// offers, with its defaults). Every change is one command on the spec, as any other edit, so it
// is undone with Ctrl+Z and solved again; the picture is the spec's graph at once (the Motion's
// until the spec's preset is at hand); an edit that would not make a graph is refused in words
// here, and the server's refusal (a 422 naming a graph field) is said here as well as in the form.

import { activeStateAt, layoutGraph, STATE_COLORS } from './graphlayout.js';
import {
  addLaw, addState, addTransition, describeGraphError, editGraph, editParameter, edgeAddress, graphOf, initialState,
  lawChoices, lawFields, lawTitle, loadPreset, makeInitial, modelNames, nameChoices, namesInGraph, parametersIn,
  parameterValue, parseValue, Refusal, removeLaw, removeState, removeTransition, renameState, statePath,
} from './graphedit.js';

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const num = (v) => (Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(6))));
const LAW_NAME_FIELDS = ['joint', 'body', 'foot'];
const edgesOf = (graph) => graph.states.flatMap((s) => (s.transitions ?? []).map((t) => ({ source: s.name, target: t.to, condition: t.condition })));

// getSpec: the current spec; commit(spec, label): replaces it by one command; getSchema: the
// control_graph task's spec schema (which law types a state may hold, their fields and defaults).
export function createGraphView(el, { bus, getSpec, commit, getSchema = () => null, fetchFn = (...a) => fetch(...a) }) {
  el.hidden = true;
  el.innerHTML = `
    <div class="panel-title">Control graph <span class="hint">click a state or an arrow to edit it</span></div>
    <svg class="graph-svg" role="group" aria-label="control graph"></svg>
    <div class="graph-active muted" aria-live="off"></div>
    <form class="graph-add-state">
      <input type="text" class="graph-new-state" aria-label="new state name" placeholder="new state name" spellcheck="false">
      <button type="submit">add state</button>
    </form>
    <div class="graph-errors" role="alert" hidden></div>
    <div class="graph-detail"></div>`;
  const svg = el.querySelector('.graph-svg');
  const activeLine = el.querySelector('.graph-active');
  const errorsBox = el.querySelector('.graph-errors');
  const detail = el.querySelector('.graph-detail');
  const addStateForm = el.querySelector('.graph-add-state');
  const presets = new Map(); // name -> GET /api/graphs/{name}
  let motion = null;
  let model = null;          // the full model of the Motion (model-detail), for the names a law takes
  let picture = null;        // {states: [name], edges: [{source, target, condition}]}: what is drawn
  let layout = null;
  let active = -1;
  let selected = null;       // {type: 'state', name} | {type: 'edge', index}
  let errors = [];           // the server's 422 entries about the graph or its parameters

  // The spec's graph when it is at hand (a preset once fetched), else the Motion's.
  function pictureNow() {
    const spec = getSpec();
    const g = spec?.kind === 'control_graph' ? graphOf(spec, presets) : null;
    if (g?.states?.length) return { states: g.states.map((s) => s.name), edges: edgesOf(g) };
    return motion ? { states: motion.graph.states, edges: motion.graph.edges } : null;
  }

  function draw() {
    picture = pictureNow();
    if (!picture) { svg.innerHTML = ''; layout = null; return; }
    if (selected?.type === 'state' && !picture.states.includes(selected.name)) selected = null;
    if (selected?.type === 'edge' && !picture.edges[selected.index]) selected = null;
    layout = layoutGraph(picture.states, picture.edges);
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
    if (motion) showActive(lastTime);
  }

  // Only the state that changed is touched: this runs on every frame of playback.
  let lastTime = 0;
  function showActive(t) {
    lastTime = t;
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
  const presetOf = (spec) => (typeof spec.graph === 'string' ? presets.get(spec.graph) : null);

  // The names a new law may take: the spec's inline model, or the Motion's model when it is the
  // spec's, else the names the graph's own laws use.
  function namesFor(spec, graph) {
    if (spec.model && typeof spec.model === 'object') return modelNames(spec.model);
    const wanted = spec.model ?? presetOf(spec)?.model;
    if (model && (!wanted || model.name === wanted)) return modelNames(model);
    return namesInGraph(graph);
  }

  const field = (attrs, label, value, note = null) => `
    <label class="graph-field${note === null ? ' wide' : ''}"><span>${esc(label)}</span>
      <input type="text" ${attrs} value="${esc(value)}" aria-label="${esc(label)}" spellcheck="false">
      ${note === null ? '' : `<span class="graph-note">${esc(note)}</span>`}</label>`;
  const options = (values, current) => values.map((v) => `<option value="${esc(v)}"${v === current ? ' selected' : ''}>${esc(v)}</option>`).join('');

  function stateEditor(spec, graph, name) {
    const base = statePath(graph, name);
    if (!base) return `<p class="muted">The spec's graph has no state ${esc(name)}.</p>`;
    const state = graph.states[Number(base.split('.')[1])];
    const names = namesFor(spec, graph);
    const used = new Set();
    const laws = (state.laws ?? []).map((law, j) => {
      const which = LAW_NAME_FIELDS.filter((k) => typeof law[k] === 'string').map((k) => `
        <label class="graph-field wide"><span>${k}</span>
          <select data-graph-path="${base}.laws.${j}.${k}" aria-label="${esc(`${lawTitle(law)} ${k}`)}">${options(nameChoices(names, law.type, k, law[k]), law[k])}</select></label>`).join('');
      const rows = lawFields(law).map(({ key, value }) => {
        parametersIn(value, graph).forEach((p) => used.add(p));
        const p = typeof value === 'string' ? parameterValue(spec, graph, value) : undefined;
        const note = p !== undefined ? `= ${num(p)}` : typeof value === 'string' ? 'expression' : '';
        return field(`data-graph-path="${base}.laws.${j}.${key}"`, `${key}`, value, note);
      }).join('');
      return `<fieldset class="graph-law"><legend>${esc(lawTitle(law))}
        <button type="button" class="graph-remove" data-remove-law="${j}" aria-label="remove law ${esc(lawTitle(law))}" title="remove this law">×</button></legend>${which}${rows}</fieldset>`;
    }).join('') || '<p class="muted">No laws: every joint is limp in this state.</p>';
    const choices = lawChoices(getSchema(), names, state.laws ?? []);
    const addLawRow = choices.length ? `
      <div class="graph-add-row">
        <select class="graph-law-type" aria-label="law type">${choices.map((c) => `<option value="${esc(c.type)}"${c.missing ? ' disabled' : ''}
          title="${esc(c.missing ?? c.description.split('\n')[0])}">${esc(c.type)}${c.missing ? ' (not for this model)' : ''}</option>`).join('')}</select>
        <button type="button" data-act="add-law">add law</button></div>` : '';
    const params = [...used].map((p) => field(`data-parameter="${esc(p)}"`, p, num(parameterValue(spec, graph, p)),
      spec.parameters?.[p] !== undefined ? 'in the spec' : 'in the graph')).join('');
    const outs = (state.transitions ?? []).map((t, k) => `
      <li><span>→ <b>${esc(t.to)}</b> when <code>${esc(t.condition)}</code></span>
        <button type="button" class="graph-remove" data-remove-transition="${k}" aria-label="remove transition ${esc(name)} to ${esc(t.to)}: ${esc(t.condition)}" title="remove this transition">×</button></li>`).join('');
    const initial = initialState(spec, graph) === name;
    return `<div class="graph-detail-title">state <b>${esc(name)}</b>${initial ? ' <span class="graph-badge">initial</span>' : ''}</div>
      ${field('class="graph-state-name"', 'state name', name)}
      <div class="graph-add-row">
        ${initial ? '' : '<button type="button" data-act="make-initial">start here</button>'}
        <button type="button" data-act="remove-state">remove state</button></div>
      ${laws}${addLawRow}
      ${params ? `<fieldset class="graph-params"><legend>parameters it uses</legend>${params}</fieldset>` : ''}
      <fieldset class="graph-params"><legend>transitions out, tried in order</legend>
        ${outs ? `<ul class="graph-transitions">${outs}</ul>` : '<p class="muted">None: the state is never left.</p>'}
        <div class="graph-add-transition">
          <select class="graph-new-target" aria-label="new transition to"><option value="">to state…</option>${options(graph.states.map((s) => s.name), null)}</select>
          <input type="text" class="graph-new-condition" aria-label="new transition condition" placeholder="when, e.g. time >= 0.2" spellcheck="false">
          <label class="graph-first"><input type="checkbox" class="graph-new-first" aria-label="tried first"> first</label>
          <button type="button" data-act="add-transition">add transition</button>
        </div></fieldset>`;
  }

  function edgeEditor(spec, graph, index) {
    const e = picture?.edges[index];
    const addr = picture && edgeAddress(picture.edges, index);
    const base = addr && statePath(graph, addr.state);
    const t = base && graph.states[Number(base.split('.')[1])].transitions?.[addr.transition];
    if (!e || !t) return '<p class="muted">The spec\'s graph has no such transition.</p>';
    const sets = Object.entries(t.set ?? {}).map(([k, v]) => `${k} = ${v}`).join(', ');
    return `<div class="graph-detail-title">transition <b>${esc(e.source)}</b> → <b>${esc(t.to)}</b></div>
      ${field(`data-graph-path="${base}.transitions.${addr.transition}.condition" class="graph-condition"`, 'condition', t.condition)}
      ${sets ? `<div class="muted">sets ${esc(sets)}</div>` : ''}
      <div class="graph-add-row"><button type="button" data-act="remove-edge">remove transition</button></div>`;
  }

  let drawing = 0;
  async function showDetail() {
    const ticket = ++drawing;
    const spec = getSpec();
    if (!selected || !picture || spec.kind !== 'control_graph') { detail.innerHTML = ''; return; }
    let graph;
    try { graph = await graphData(spec); } catch (err) { detail.innerHTML = `<p class="field-error">${esc(err.message)}</p>`; return; }
    if (ticket !== drawing) return; // a later selection or spec won
    if (!graph) { detail.innerHTML = '<p class="muted">The spec has no graph to edit.</p>'; return; }
    const keep = document.activeElement && detail.contains(document.activeElement) ? document.activeElement.getAttribute('aria-label') : null;
    // What is typed or picked in the add rows stays across a redraw (a run ending, the model arriving).
    const key = JSON.stringify(selected);
    const drafts = key === shown ? DRAFTS.map((q) => { const e = detail.querySelector(q); return e && (e.type === 'checkbox' ? e.checked : e.value); }) : [];
    detail.innerHTML = selected.type === 'state' ? stateEditor(spec, graph, selected.name) : edgeEditor(spec, graph, selected.index);
    shown = key;
    drafts.forEach((v, i) => {
      const e = detail.querySelector(DRAFTS[i]);
      if (!e || v == null) return;
      if (e.type === 'checkbox') e.checked = v;
      else if (e.tagName !== 'SELECT' || [...e.options].some((o) => o.value === v && !o.disabled)) e.value = v;
    });
    if (keep) detail.querySelector(`[aria-label="${CSS.escape(keep)}"]`)?.focus();
    markInvalid();
  }
  let shown = null; // the selection the editor was last drawn for
  const DRAFTS = ['.graph-new-target', '.graph-new-condition', '.graph-new-first', '.graph-law-type'];

  function select(sel) {
    selected = sel;
    for (const g of svg.querySelectorAll('.selected')) g.classList.remove('selected');
    if (sel?.type === 'state') svg.querySelector(`.graph-node[data-state="${CSS.escape(sel.name)}"]`)?.classList.add('selected');
    if (sel?.type === 'edge') svg.querySelector(`.graph-edge[data-edge="${sel.index}"]`)?.classList.add('selected');
    showDetail();
  }

  async function commitInput(input) {
    const spec = getSpec();
    const value = input.tagName === 'SELECT' ? input.value : parseValue(input.value);
    try {
      if (input.classList.contains('graph-state-name')) {
        await graphData(spec);
        const { spec: next, label, name } = renameState(spec, presetOf(spec), selected.name, input.value);
        selected = { type: 'state', name };
        done(next, label);
        return;
      }
      if (input.dataset.parameter) {
        const name = input.dataset.parameter;
        if (typeof value !== 'number') { showLocal(`${name}: a parameter is a number, not "${input.value}"`); return; }
        if (value === parameterValue(spec, await graphData(spec), name)) return;
        commit(editParameter(spec, name, value), `parameter ${name} = ${value}`);
        return;
      }
      const path = input.dataset.graphPath;
      if (!path) return;
      if (value === null) { showLocal(`${input.getAttribute('aria-label')}: give a number or an expression`); return; }
      const graph = await graphData(spec);
      const before = path.split('.').reduce((v, k) => v?.[k], graph);
      if (value === before) return;
      const [, i, ...rest] = path.split('.');
      commit(editGraph(spec, presetOf(spec), path, value), `${graph.states[Number(i)].name} ${rest.join('.')} = ${value}`);
    } catch (err) {
      showLocal(err.message);
    }
  }

  // A structural edit: its new spec committed, or its refusal said.
  function done(spec, label) {
    clearLocal();
    commit(spec, label);
  }
  async function structural(make) {
    const spec = getSpec();
    try {
      await graphData(spec);
      const out = make(spec, presetOf(spec));
      if (out.select !== undefined) selected = out.select;
      done(out.spec, out.label);
    } catch (err) {
      if (err instanceof Refusal) showLocal(err.message); else showLocal(err.message ?? String(err));
    }
  }

  function act(button) {
    const what = button.dataset.act;
    const name = selected?.type === 'state' ? selected.name : null;
    if (what === 'remove-state') {
      structural((spec, preset) => ({ ...removeState(spec, preset, name), select: null }));
    } else if (what === 'make-initial') {
      structural((spec, preset) => makeInitial(spec, preset, name));
    } else if (what === 'add-law') {
      const type = detail.querySelector('.graph-law-type')?.value;
      structural((spec, preset) => {
        const graph = graphOf(spec, presets);
        const state = graph.states.find((s) => s.name === name);
        const choice = lawChoices(getSchema(), namesFor(spec, graph), state?.laws ?? []).find((c) => c.type === type);
        if (!choice) throw new Refusal(`the server's schema offers no law ${type ?? ''}`);
        if (choice.missing) throw new Refusal(`a ${type} law cannot go here: ${choice.missing}`);
        return addLaw(spec, preset, name, choice.law);
      });
    } else if (what === 'add-transition') {
      const to = detail.querySelector('.graph-new-target')?.value;
      const condition = detail.querySelector('.graph-new-condition')?.value;
      const first = detail.querySelector('.graph-new-first')?.checked ?? false;
      structural((spec, preset) => {
        const out = addTransition(spec, preset, name, to, condition, { first });
        for (const q of DRAFTS.slice(0, 3)) {
          const e = detail.querySelector(q);
          if (e?.type === 'checkbox') e.checked = false; else if (e) e.value = '';
        }
        return out;
      });
    } else if (what === 'remove-edge') {
      const addr = picture && selected?.type === 'edge' ? edgeAddress(picture.edges, selected.index) : null;
      if (!addr) return;
      structural((spec, preset) => ({ ...removeTransition(spec, preset, addr.state, addr.transition), select: { type: 'state', name: addr.state } }));
    }
  }

  // --- errors -------------------------------------------------------------------------------
  function showErrors(lines) {
    errorsBox.hidden = lines.length === 0;
    errorsBox.innerHTML = lines.length ? `<b>The server refused the graph:</b><ul>${lines.map((l) => `<li>${esc(l)}</li>`).join('')}</ul>` : '';
  }
  const showLocal = (message) => { errorsBox.hidden = false; errorsBox.dataset.local = '1'; errorsBox.innerHTML = `<b>Not sent:</b> ${esc(message)}`; };
  function clearLocal() {
    if (!errorsBox.dataset.local) return;
    delete errorsBox.dataset.local;
    showErrors(errors.map((d) => describeGraphError(d, graphOf(getSpec(), presets))).filter(Boolean));
  }

  function fieldOf(d) {
    const loc = (d.loc ?? String(d.field ?? '').split('.')).map(String);
    const at = loc.indexOf('graph');
    if (at >= 0) return { path: loc.slice(at + 1).join('.') };
    if (loc[0] === 'parameters' && loc[1]) return { parameter: loc[1] };
    return null;
  }
  function markInvalid() {
    for (const input of detail.querySelectorAll('input, select')) {
      const bad = errors.some((d) => {
        const f = fieldOf(d);
        return f && (f.path ? input.dataset.graphPath && (f.path === input.dataset.graphPath || f.path.startsWith(`${input.dataset.graphPath}.`))
          : f.parameter === input.dataset.parameter);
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
  addStateForm.addEventListener('submit', (e) => {
    e.preventDefault();
    const input = addStateForm.querySelector('input');
    structural((spec, preset) => {
      const out = addState(spec, preset, input.value);
      input.value = '';
      return { ...out, select: { type: 'state', name: out.name } };
    });
  });
  detail.addEventListener('change', (e) => {
    if (e.target.matches('input[data-graph-path], input[data-parameter], input.graph-state-name, select[data-graph-path]')) commitInput(e.target);
  });
  detail.addEventListener('click', (e) => {
    const b = e.target.closest('button');
    if (!b) return;
    if (b.dataset.act) { act(b); return; }
    if (b.dataset.removeLaw !== undefined) {
      const name = selected?.name;
      structural((spec, preset) => removeLaw(spec, preset, name, Number(b.dataset.removeLaw)));
    } else if (b.dataset.removeTransition !== undefined) {
      const name = selected?.name;
      structural((spec, preset) => removeTransition(spec, preset, name, Number(b.dataset.removeTransition)));
    }
  });
  detail.addEventListener('keydown', (e) => {
    if (e.key !== 'Enter' || !e.target.matches('input[type="text"]')) return;
    e.preventDefault();
    if (e.target.classList.contains('graph-new-condition')) act(detail.querySelector('[data-act="add-transition"]'));
    else e.target.dispatchEvent(new Event('change', { bubbles: true }));
  });

  // A preset's data, fetched once, replaces the Motion's picture of it.
  async function drawSpec() {
    const spec = getSpec();
    if (spec?.kind === 'control_graph' && typeof spec.graph === 'string' && !presets.has(spec.graph)) {
      try { await loadPreset(spec.graph, presets, fetchFn); } catch { /* the Motion's picture stays */ }
    }
    if (!motion) return;
    draw();
    showDetail();
  }

  bus.on('motion', ({ motion: m }) => {
    motion = m?.graph?.states?.length ? m : null;
    el.hidden = !motion;
    if (!motion) { svg.innerHTML = ''; detail.innerHTML = ''; selected = null; picture = null; return; }
    lastTime = m.times[0] ?? 0;
    draw();
    showDetail();
    drawSpec();
  });
  bus.on('model-detail', (m) => { model = m ?? null; if (selected?.type === 'state') showDetail(); });
  bus.on('time', showActive);
  bus.on('spec-changed', ({ spec }) => {
    if (spec.kind !== 'control_graph' || !motion) return;
    draw();
    showDetail();
    drawSpec();
  });
  bus.on('spec-errors', (e) => {
    const graph = graphOf(getSpec(), presets);
    errors = (e?.detail ?? []).filter((d) => fieldOf(d));
    delete errorsBox.dataset.local;
    showErrors(errors.map((d) => describeGraphError(d, graph)).filter(Boolean));
    markInvalid();
  });

  return {
    select,
    get active() { return active; },
    get layout() { return layout; },
    get picture() { return picture; },
  };
}

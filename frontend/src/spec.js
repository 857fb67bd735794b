// The raw JSON spec editor. It shows the current spec, tells in words why a spec was
// refused (bad JSON here, or the server's 422 details, field by field), and hands edited
// text back as a spec when the user solves.

const escapeHtml = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

// "Unexpected token } in JSON at position 42" -> the same with a line and column a person can find.
function jsonError(text, err) {
  const m = /position (\d+)/.exec(err.message);
  if (!m) return err.message;
  const before = text.slice(0, Number(m[1]));
  const line = before.split('\n').length;
  const col = before.length - before.lastIndexOf('\n');
  return `${err.message.replace(/ in JSON at position \d+.*$/, '')} (line ${line}, column ${col})`;
}

// 422 detail -> the field path a person reads ("mass", "target.x"), without the "body" prefix.
function fieldOf(d) {
  if (d.field) return d.field;
  const loc = (d.loc ?? []).filter((p, i) => !(i === 0 && p === 'body'));
  return loc.join('.') || 'spec';
}

export function createSpecEditor(el, { onSolve, defaultSpec }) {
  el.innerHTML = `
    <div class="hint">JSON, sent as is to POST /api/jobs; Ctrl+Enter or Solve sends it</div>
    <textarea class="spec-text" spellcheck="false" aria-label="task spec (JSON)"></textarea>
    <div class="spec-errors" role="alert" hidden></div>
    <div class="row">
      <button data-act="format" title="re-indent the JSON">Format</button>
      <button data-act="reset" title="put back this kind's default spec">Default</button>
    </div>`;
  const text = el.querySelector('.spec-text');
  const errors = el.querySelector('.spec-errors');
  let shown = '';

  function setSpec(spec) {
    const next = JSON.stringify(spec, null, 2);
    // The same spec shown again (a motion arrived) keeps what is being typed over it.
    if (next === shown && text.value !== shown) return;
    shown = next;
    text.value = shown;
    text.rows = Math.min(Math.max(shown.split('\n').length, 6), 24);
  }

  // {spec} when the text parses to an object, {error} in words otherwise.
  function read() {
    try {
      const spec = JSON.parse(text.value);
      if (spec === null || typeof spec !== 'object' || Array.isArray(spec)) return { error: 'The spec must be a JSON object, like {"kind": "particle", ...}.' };
      return { spec };
    } catch (err) {
      return { error: `The spec is not valid JSON: ${jsonError(text.value, err)}.` };
    }
  }

  function showErrors(e) {
    if (!e) { errors.hidden = true; errors.innerHTML = ''; text.classList.remove('invalid'); return; }
    const items = Array.isArray(e.detail)
      ? e.detail.map((d) => `<li><code>${escapeHtml(fieldOf(d))}</code> ${escapeHtml(d.msg ?? '')}</li>`).join('')
      : '';
    errors.innerHTML = `<div class="spec-error-title">${escapeHtml(e.title ?? 'The server refused this spec')}</div>`
      + (items ? `<ul>${items}</ul>` : `<div>${escapeHtml(e.message ?? '')}</div>`);
    errors.hidden = false;
    text.classList.add('invalid');
  }

  el.querySelector('[data-act=format]').addEventListener('click', () => {
    const r = read();
    if (r.error) showErrors({ title: 'Cannot format', message: r.error });
    else { text.value = JSON.stringify(r.spec, null, 2); showErrors(null); }
  });
  el.querySelector('[data-act=reset]').addEventListener('click', () => {
    const spec = typeof defaultSpec === 'function' ? defaultSpec() : defaultSpec;
    text.value = JSON.stringify(spec, null, 2);
    showErrors(null);
  });
  // Ctrl+Enter solves from the editor; the textarea keeps its own Ctrl+Z for typing.
  text.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) { e.preventDefault(); onSolve(); }
  });

  return {
    setSpec, read, showErrors,
    get dirty() { return text.value !== shown; },
    textarea: text,
  };
}

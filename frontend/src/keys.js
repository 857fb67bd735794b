// The page's keys in one table: the keydown handler and the `?` overlay both read it, so the
// overlay never lists a key that does nothing. Space plays and pauses wherever the focus is
// (a button or checkbox just clicked keeps it, and would otherwise be pressed again), except
// while typing in a text or number field or choosing in a list, which keep their own keys.

const esc = (s) => String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

export const SHORTCUTS = [
  { keys: ['Space'], what: 'play / pause (also with a button or checkbox focused; not while typing)' },
  { keys: [',', '.'], what: 'previous / next sample' },
  { keys: ['F'], what: 'frame the motion' },
  { keys: ['G'], what: 'follow the root body on / off' },
  { keys: ['Ctrl+Z', 'Ctrl+Shift+Z'], what: 'undo / redo (outside text fields, which keep their own)' },
  { keys: ['Ctrl+Enter'], what: 'solve (in the JSON editor)' },
  { keys: ['?'], what: 'this list' },
  { keys: ['Esc'], what: 'close it' },
];

// Inputs whose keys are text: everything but the clickable kinds.
const NOT_TYPED = new Set(['checkbox', 'radio', 'range', 'button', 'submit', 'reset', 'color', 'file', 'image']);
export function isTyping(target) {
  if (!target || !target.tagName) return false;
  const tag = target.tagName.toLowerCase();
  if (tag === 'textarea' || tag === 'select' || target.isContentEditable) return true;
  return tag === 'input' && !NOT_TYPED.has(String(target.type || 'text').toLowerCase());
}

// actions: {toggle, step(n), frame, follow, undo, redo}; busy(): a drag is under way (no undo
// in the middle of one).
export function createKeys({ overlay, button, actions, busy = () => false }) {
  overlay.innerHTML = `
    <div class="keys-card">
      <div class="keys-head"><b>Keyboard shortcuts</b><button class="keys-close" aria-label="close shortcuts">Esc</button></div>
      <table>${SHORTCUTS.map((s) => `<tr><td>${s.keys.map((k) => `<kbd>${esc(k)}</kbd>`).join(' ')}</td><td>${esc(s.what)}</td></tr>`).join('')}</table>
      <div class="muted">Drag in the view to orbit, wheel to zoom; drag a marker's arrow to edit the spec.</div>
    </div>`;
  let returnFocus = null;
  const isOpen = () => !overlay.hidden;
  function open() {
    returnFocus = document.activeElement;
    overlay.hidden = false;
    overlay.querySelector('.keys-close').focus();
  }
  function close() {
    overlay.hidden = true;
    returnFocus?.focus?.();
    returnFocus = null;
  }
  button?.addEventListener('click', () => (isOpen() ? close() : open()));
  overlay.addEventListener('click', (e) => { if (e.target === overlay || e.target.closest('.keys-close')) close(); });

  // Capture: before a focused control sees the key (a checkbox would toggle on space).
  document.addEventListener('keydown', (e) => {
    if (isOpen()) {
      if (e.key === 'Escape' || e.key === '?') { e.preventDefault(); close(); }
      return;
    }
    if (isTyping(e.target)) return; // typing keeps its own keys
    const mod = e.ctrlKey || e.metaKey;
    const key = e.key.toLowerCase();
    if (mod && key === 'z' && !busy()) { e.preventDefault(); if (e.shiftKey) actions.redo(); else actions.undo(); }
    else if (mod && key === 'y' && !busy()) { e.preventDefault(); actions.redo(); }
    else if (mod || e.altKey) return;
    else if (e.key === ' ') { e.preventDefault(); if (!e.repeat) actions.toggle(); }
    else if (e.key === '?') { e.preventDefault(); open(); }
    else if (e.key === ',') actions.step(-1);
    else if (e.key === '.') actions.step(1);
    else if (key === 'f') actions.frame();
    else if (key === 'g') actions.follow();
  }, true);
  // A button or checkbox acts on space's release: that release belongs to play / pause too.
  document.addEventListener('keyup', (e) => { if (e.key === ' ' && !isTyping(e.target) && !isOpen()) e.preventDefault(); }, true);

  return { open, close, get isOpen() { return isOpen(); } };
}

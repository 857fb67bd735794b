// The side panel's tabs (Task, Results, Jobs, View): one pane shown at a time under the status
// strip, which stays in sight whatever the tab. Arrow keys move between tabs (the ARIA tabs
// pattern). A refused spec brings the Task tab forward, since its fields say why.

export function createSideTabs(root, { bus }) {
  const tabs = [...root.querySelectorAll('[data-side-tab]')];
  let current = null;
  function show(name) {
    current = name;
    for (const t of tabs) {
      const on = t.dataset.sideTab === name;
      t.setAttribute('aria-selected', String(on));
      t.tabIndex = on ? 0 : -1;
      document.getElementById(t.getAttribute('aria-controls')).hidden = !on;
    }
    bus.emit('side-tab', name);
  }
  for (const t of tabs) {
    t.addEventListener('click', () => show(t.dataset.sideTab));
    t.addEventListener('keydown', (e) => {
      const step = e.key === 'ArrowRight' ? 1 : e.key === 'ArrowLeft' ? -1 : 0;
      if (!step) return;
      e.preventDefault();
      const next = tabs[(tabs.indexOf(t) + step + tabs.length) % tabs.length];
      show(next.dataset.sideTab);
      next.focus();
    });
  }
  bus.on('spec-errors', (e) => { if (e && current !== 'task') show('task'); });
  show(tabs[0].dataset.sideTab);
  return { show, get current() { return current; } };
}

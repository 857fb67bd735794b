// lil-gui bound to one plain settings object (time scale, loop, view toggles) plus a few
// actions. Other modules read `settings` directly; nothing is copied.

import GUI from 'lil-gui';

export function createGui(el, { settings, actions }) {
  const gui = new GUI({ container: el, title: 'Playback & view' });
  gui.add(settings, 'timeScale', 0.05, 2, 0.05).name('time scale');
  gui.add(settings, 'loop').name('loop');
  gui.add(actions, 'stepBack').name('◀ previous sample');
  gui.add(actions, 'stepForward').name('next sample ▶');
  const view = gui.addFolder('View');
  view.add(settings, 'shadows').name('shadows').onChange(actions.setShadows);
  view.add(settings, 'grid').name('grid').onChange(actions.setGrid);
  view.add(settings, 'trails').name('body paths').onChange(actions.setTrails);
  view.add(actions, 'frame').name('frame the motion (F)');
  const edit = gui.addFolder('Edit');
  edit.add(actions, 'undo').name('undo (Ctrl+Z)');
  edit.add(actions, 'redo').name('redo (Ctrl+Shift+Z)');
  return gui;
}

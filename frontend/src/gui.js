// lil-gui bound to one plain settings object (time scale, loop, view toggles, compare mode, warm
// start) plus actions. Other modules read `settings` directly; nothing is copied. The trail
// folder lists the current motion's bodies, each with a checkbox; the ghost folder (shown only
// for a motion with ghosts) a checkbox per ghost, bound to settings.ghosts[name]; the Export folder
// a button per file the server writes (exportFormats), then JSON and a screenshot.

import GUI from 'lil-gui';

export function createGui(el, { settings, actions, exportFormats = {} }) {
  const gui = new GUI({ container: el, title: 'Playback & view' });
  gui.add(settings, 'timeScale', 0.05, 2, 0.05).name('speed').onChange(actions.settingsChanged);
  gui.add(settings, 'loop').name('loop').onChange(actions.settingsChanged);
  gui.add(actions, 'stepBack').name('◀ previous sample');
  gui.add(actions, 'stepForward').name('next sample ▶');
  // The software renderer takes most of a core; a solver on this machine needs it (solvepause.js).
  gui.add(settings, 'pauseWhileSolving').name('pause while solving');
  const view = gui.addFolder('View');
  view.add(settings, 'shadows').name('shadows').onChange(actions.setShadows);
  view.add(settings, 'grid').name('grid').onChange(actions.setGrid);
  view.add(settings, 'trails').name('trails').onChange(actions.setTrails);
  view.add(settings, 'arrows').name('contact forces').onChange(actions.setArrows);
  view.add(settings, 'compare', { off: 'off', ghost: 'ghost', 'side by side': 'beside' }).name('compare').onChange(actions.setCompare);
  view.add(actions, 'frame').name('frame the motion (F)');
  view.add(settings, 'follow').name('follow the root body (G)').onChange(actions.setFollow);
  const trails = gui.addFolder('Trails of bodies').close();
  let trailControllers = [];
  const ghosts = gui.addFolder('Ghosts');
  ghosts.hide();
  let ghostControllers = [];
  const edit = gui.addFolder('Edit');
  edit.add(settings, 'warmStart').name('warm-start re-solves');
  edit.add(actions, 'undo').name('undo (Ctrl+Z)');
  edit.add(actions, 'redo').name('redo (Ctrl+Shift+Z)');
  const save = gui.addFolder('Export');
  // one button per file the server writes: {format: label}, each calling actions.exportResult(format)
  const results = Object.fromEntries(Object.keys(exportFormats).map((f) => [f, () => actions.exportResult(f)]));
  for (const [format, label] of Object.entries(exportFormats)) save.add(results, format).name(label);
  save.add(actions, 'exportJson').name('Motion (.json)');
  save.add(actions, 'screenshot').name('screenshot (.png)');

  return {
    gui,
    // Shows settings changed elsewhere (the timeline's speed and loop, a comparison picked from
    // the jobs); lil-gui's listen() would poll them every frame instead.
    refresh() { for (const c of gui.controllersRecursive()) c.updateDisplay(); },
    // names: every body of the motion; chosen: those with a trail now.
    setTrailBodies(names, chosen) {
      for (const c of trailControllers) c.destroy();
      const picks = Object.fromEntries(names.map((n) => [n, chosen.includes(n)]));
      trailControllers = names.map((n) => trails.add(picks, n).onChange(() => actions.setTrailBodies(names.filter((m) => picks[m]))));
    },
    // list: [{name, label}] of the motion's ghosts; a ghost keeps its toggle across solves by name.
    setGhosts(list) {
      for (const c of ghostControllers) c.destroy();
      settings.ghosts ??= {};
      for (const g of list) settings.ghosts[g.name] ??= true;
      ghostControllers = list.map((g) => ghosts.add(settings.ghosts, g.name).name(`ghost: ${g.label || g.name}`).onChange(actions.setGhosts));
      ghosts.show(list.length > 0);
    },
  };
}

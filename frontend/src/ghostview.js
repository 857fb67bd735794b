// A composed motion's ghosts in the scene: each a faint copy of the figure (transparent and
// desaturated, so it never reads as the result) posed from the ghost's own body tracks at the
// playhead. Each is a layer (layer.js) of the ghost as a Motion (composed.js), so posing it is the
// same clip and mixer seek as the figure's. settings.ghosts[name] = false hides one.

import { createLayer } from './layer.js';
import { ghostMotion, ghostShown } from './composed.js';

const OPACITY = 0.28;
const SATURATION = 0.2; // of the figure's own colours

function fade(root) {
  const hsl = {};
  root.traverse((o) => {
    if (!o.isMesh) return;
    o.material.color.getHSL(hsl); // the material is the layer's own clone (layer.js ghostly)
    o.material.color.setHSL(hsl.h, hsl.s * SATURATION, hsl.l);
    o.material.opacity = OPACITY;
    o.receiveShadow = false;
  });
}

export function createGhostView({ bus, viewport, settings }) {
  let layers = []; // [{name, label, layer}]
  let time = 0;

  function clear() {
    for (const g of layers) g.layer.dispose();
    layers = [];
  }

  function build(motion) {
    clear();
    for (const ghost of motion?.ghosts ?? []) {
      const layer = createLayer(viewport.scene, ghostMotion(motion, ghost), { ghost: true });
      layer.group.name = `ghost:${ghost.name}`;
      fade(layer.bodies);
      layers.push({ name: ghost.name, label: ghost.label || ghost.name, layer });
    }
    show();
  }

  function show() {
    for (const g of layers) {
      g.layer.group.visible = ghostShown(settings.ghosts, g.name);
      g.layer.seek(time);
    }
    viewport.requestRender();
  }

  // Playback moves the ghosts too: partial frames redraw where they are as well.
  viewport.addMoving(() => layers.filter((g) => g.layer.group.visible).map((g) => g.layer.bodies));
  bus.on('motion', ({ motion }) => build(motion));
  bus.on('time', (t) => { time = t; for (const g of layers) g.layer.seek(t); });
  bus.on('ghosts', show);

  return {
    get layers() { return layers.map(({ name, label, layer }) => ({ name, label, visible: layer.group.visible, bodies: layer.bodies })); },
  };
}

// Render on demand: requestRender() draws one frame; animators (playback while playing) keep
// frames coming only as long as they are there. On a software renderer two economies apply
// while things move: only the part of the canvas where they are is redrawn (dirtyrect.js), and
// the pixel ratio drops while frames come slower than the target rate (resolution.js).

import * as THREE from 'three';
import { boxAndShadow, screenRect, unionRect, worldBox } from './dirtyrect.js';
import { createResolutionGovernor } from './resolution.js';

// moving(): the objects a playback step moves (their boxes and shadows bound a partial frame).
export function createRenderLoop({ container, renderer, scene, camera, labels, software, params, fullRatio, sun, ground, moving }) {
  const animators = new Set();
  const stats = { framesRendered: 0, partialFrames: 0, pixelRatio: fullRatio, antialias: renderer.getContextAttributes().antialias, software };
  const size = { w: 1, h: 1 }; // the view's CSS size, kept by resize() so no frame asks the layout
  let scheduled = false;
  let lastNow = null;

  // ?fullres=1 keeps full resolution while playing; ?partial=0 / =1 turns partial frames off / on.
  const governor = createResolutionGovernor({ full: fullRatio, min: params.get('fullres') === '1' ? fullRatio : fullRatio * 0.5 });
  let playRatio = fullRatio;
  const partialFrames = params.get('partial') === '1' || (software && params.get('partial') !== '0');
  let fullNeeded = true;
  let lastRect = null;

  // `partial`: only what moves changed (a playback step); anything else redraws it all.
  function requestRender({ partial = false } = {}) {
    if (!partial) fullNeeded = true;
    if (scheduled) return;
    scheduled = true;
    requestAnimationFrame(frame);
  }

  const towardSun = new THREE.Vector3();
  // Where the moving things of this frame are on screen (CSS px, y up), or null if unknown.
  function movingRect() {
    const b = worldBox(moving());
    if (b.isEmpty()) return { x: 0, y: 0, w: 0, h: 0 };
    towardSun.copy(sun.position).sub(sun.target.position).normalize();
    return screenRect(boxAndShadow(b, renderer.shadowMap.enabled ? towardSun : null, ground.position.y), camera, size.w, size.h, 6);
  }

  // The union of where things were and where they are now is redrawn; the rest of the canvas
  // keeps the last frame (preserveDrawingBuffer).
  function draw() {
    const now = partialFrames ? movingRect() : null;
    const rect = !fullNeeded && now && lastRect ? unionRect(lastRect, now) : null;
    if (rect) {
      renderer.setScissorTest(true);
      renderer.setScissor(rect.x, rect.y, rect.w, rect.h);
      renderer.render(scene, camera);
      renderer.setScissorTest(false);
      stats.partialFrames += 1;
    } else {
      renderer.render(scene, camera);
    }
    lastRect = now;
    fullNeeded = false;
  }

  function setRatio(r) {
    if (r === renderer.getPixelRatio()) return;
    renderer.setPixelRatio(r);
    renderer.setSize(size.w, size.h);
    stats.pixelRatio = r;
    fullNeeded = true;
  }

  function frame(now) {
    scheduled = false;
    const dt = lastNow === null ? 0 : Math.min((now - lastNow) / 1000, 0.25); // no leap after a hidden tab
    if (animators.size && dt > 0) setRatio(governor.frame(dt));
    for (const step of [...animators]) step(dt);
    draw();
    labels.render(scene, camera);
    stats.framesRendered += 1;
    if (animators.size) { lastNow = now; requestRender({ partial: true }); return; } // animators ask for more themselves
    lastNow = null;
    // Still again: one more frame at full resolution; the next playback starts where this one was.
    if (renderer.getPixelRatio() !== fullRatio) { playRatio = governor.still(); setRatio(fullRatio); requestRender(); }
  }

  // An animator is called with dt (s) once per frame until removed; returns the remover.
  function addAnimator(step) {
    if (animators.size === 0) governor.resume(playRatio);
    animators.add(step);
    requestRender({ partial: true });
    return () => animators.delete(step);
  }

  function resize() {
    const { clientWidth: w, clientHeight: h } = container;
    if (w === 0 || h === 0) return;
    size.w = w;
    size.h = h;
    renderer.setSize(w, h);
    labels.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestRender();
  }
  new ResizeObserver(resize).observe(container);
  resize();

  return {
    requestRender, addAnimator, stats,
    renderNow() { fullNeeded = true; draw(); labels.render(scene, camera); },
  };
}

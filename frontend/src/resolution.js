// Dynamic resolution while playing: when frames come slower than the target rate, the view is
// drawn with fewer pixels (a lower pixel ratio, the canvas keeps its size on screen), and with
// more again when there is room; a still view is always drawn at full resolution. A software
// renderer (SwiftShader in headless Chromium) pays per pixel, so this is what keeps playback
// smooth there. Pure: the viewport feeds it frame intervals and applies what it answers.

export const SOFTWARE_RENDERER = /swiftshader|llvmpipe|softpipe|software/i;

// Whether WebGL here is drawn by the CPU (decided once, from a throwaway context).
export function isSoftwareRenderer() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER) ?? '');
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return SOFTWARE_RENDERER.test(name);
  } catch {
    return false;
  }
}

// full: the pixel ratio of a still view; min: the lowest while playing; target: frames per second.
export function createResolutionGovernor({ full = 1, min = 0.5, target = 58, step = 0.1, window = 12 } = {}) {
  let ratio = full;
  let intervals = [];
  return {
    get ratio() { return ratio; },
    // One frame interval (s) while playing -> the pixel ratio to draw the next frames with.
    frame(dt) {
      if (!(dt > 0)) return ratio;
      intervals.push(dt);
      if (intervals.length < window) return ratio;
      const sorted = [...intervals].sort((a, b) => a - b);
      const typical = sorted[Math.floor(sorted.length / 2)];
      intervals = [];
      const fps = 1 / typical;
      if (fps < target && ratio > min) ratio = Math.max(min, Number((ratio - step).toFixed(2)));
      else if (fps > target * 1.08 && ratio < full) ratio = Math.min(full, Number((ratio + step).toFixed(2)));
      return ratio;
    },
    // A still view: full resolution again (the next playback starts from where this one ended).
    still() { intervals = []; const last = ratio; ratio = full; return last; },
    resume(previous) { ratio = Math.min(full, Math.max(min, previous ?? full)); },
  };
}

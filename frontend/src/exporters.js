// Exports of what the page shows: the current motion as glTF (its bodies and their animation,
// written by three.js's GLTFExporter), the Motion as JSON (the server's own text when the motion
// came from a job), and a screenshot of the view. Each returns what it saved, for tests.

import { api } from './api.js';

export function download(filename, blob) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

const stem = (motion, jobId) => `physanim-${motion?.kind ?? 'motion'}-${(jobId ?? 'local').slice(0, 8)}`;

// The bodies of a layer (layer.js) and its clip -> a glTF 2.0 document (JSON, buffers embedded).
// The exporter is loaded on first use: it is not needed to open the page.
export async function motionToGltf(layer) {
  const { GLTFExporter } = await import('three/addons/exporters/GLTFExporter.js');
  // The bodies' group is exported with its own (identity) transform: a compared motion's
  // offset belongs to the layer above it, not to the motion.
  return new GLTFExporter().parseAsync(layer.bodies, { binary: false, animations: [layer.player.clip], trs: true, onlyVisible: false });
}

export function createExporters({ viewport, getMotion, getJobId }) {
  return {
    async gltf() {
      const layer = viewport.current;
      if (!layer) throw new Error('no motion to export yet');
      const gltf = await motionToGltf(layer);
      gltf.asset = { ...gltf.asset, extras: { ...(gltf.asset?.extras ?? {}), physanim: { kind: getMotion()?.kind, job: getJobId() } } };
      download(`${stem(getMotion(), getJobId())}.gltf`, new Blob([JSON.stringify(gltf)], { type: 'model/gltf+json' }));
      return gltf;
    },
    async json() {
      const motion = getMotion();
      if (!motion) throw new Error('no motion to export yet');
      const id = getJobId();
      let text = null;
      if (id) { try { text = await api.resultText(id); } catch { /* a motion not from this server: the page's copy */ } }
      text ??= JSON.stringify(motion);
      download(`${stem(motion, id)}.json`, new Blob([text], { type: 'application/json' }));
      return text.length;
    },
    async screenshot() {
      viewport.renderNow();
      const blob = await new Promise((resolve) => viewport.renderer.domElement.toBlob(resolve, 'image/png'));
      download(`${stem(getMotion(), getJobId())}.png`, blob);
      return blob.size;
    },
  };
}

// Exports of the current result: the files the server writes from a job's Motion (glTF binary
// and JSON, BVH, CSV: GET /api/jobs/{id}/result?format=...), the Motion as JSON (the server's own
// text when the motion came from a job), and a screenshot of the view. Each returns what it saved,
// for tests.

import { api } from './api.js';

// What the Export folder offers from the server, in its order: format name -> label.
export const RESULT_FORMATS = {
  glb: 'glTF binary (.glb)',
  gltf: 'glTF (.gltf)',
  bvh: 'BVH (.bvh)',
  csv: 'CSV (.csv)',
};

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

export function createExporters({ viewport, getMotion, getJobId }) {
  return {
    // The server writes the file (the page's copy of a motion may be packed to float32, and only
    // the server has the model a BVH skeleton needs); a motion that is no job's cannot be exported.
    async result(format) {
      const motion = getMotion();
      const id = getJobId();
      if (!motion || !id) throw new Error('no solved job to export yet');
      const blob = await api.resultFile(id, format);
      download(`${stem(motion, id)}.${format}`, blob);
      return blob.size;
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

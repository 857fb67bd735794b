// Where on screen a playback frame changes anything: the moving bodies, their contact arrows,
// and their shadows on the floor. Redrawing only that rectangle (the rest of the canvas keeps
// the last frame, which preserveDrawingBuffer retains) is what lets a software renderer play a
// figure over a floor that fills the view: the floor's pixels are most of the cost of a frame.

import { Box3, Vector3 } from 'three';

const box = new Box3();
const part = new Box3();
const p = new Vector3();

// The world box of what is visible of the given objects (meshes and lines, by their geometry's
// bounds); empty if nothing is.
export function worldBox(objects) {
  box.makeEmpty();
  const visit = (o) => {
    if (!o.visible) return;
    if (o.geometry) {
      if (!o.geometry.boundingBox) o.geometry.computeBoundingBox();
      part.copy(o.geometry.boundingBox).applyMatrix4(o.matrixWorld);
      box.union(part);
    }
    for (const c of o.children) visit(c);
  };
  for (const o of objects) {
    if (!o) continue;
    o.updateWorldMatrix(true, true);
    visit(o);
  }
  return box;
}

// The 8 corners of a box, and their shadows on the plane y = groundY along the light's direction
// (from the lit point towards the light); returns the points.
export function boxAndShadow(b, towardLight, groundY) {
  const pts = [];
  for (let i = 0; i < 8; i++) {
    const c = new Vector3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
    pts.push(c);
    if (towardLight && towardLight.y > 1e-3) {
      const drop = Math.max(c.y - groundY, 0) / towardLight.y;
      pts.push(c.clone().addScaledVector(towardLight, -drop));
    }
  }
  return pts;
}

// World points -> the rectangle they cover on a canvas of width x height CSS pixels, as
// {x, y, w, h} with y from the bottom (WebGL's scissor), grown by `margin`, clipped to the
// canvas; null when a point is behind the camera (then only a full redraw is safe).
export function screenRect(points, camera, width, height, margin = 4) {
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  for (const w of points) {
    p.copy(w).project(camera);
    if (p.z < -1 || p.z > 1) return null;
    const x = ((p.x + 1) / 2) * width;
    const y = ((p.y + 1) / 2) * height;
    x0 = Math.min(x0, x); x1 = Math.max(x1, x);
    y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  if (!Number.isFinite(x0)) return { x: 0, y: 0, w: 0, h: 0 };
  const x = Math.max(Math.floor(x0 - margin), 0);
  const y = Math.max(Math.floor(y0 - margin), 0);
  return { x, y, w: Math.max(Math.min(Math.ceil(x1 + margin), width) - x, 0), h: Math.max(Math.min(Math.ceil(y1 + margin), height) - y, 0) };
}

export function unionRect(a, b) {
  if (!a || a.w === 0 || a.h === 0) return b;
  if (!b || b.w === 0 || b.h === 0) return a;
  const x = Math.min(a.x, b.x);
  const y = Math.min(a.y, b.y);
  return { x, y, w: Math.max(a.x + a.w, b.x + b.w) - x, h: Math.max(a.y + a.h, b.y + b.h) - y };
}

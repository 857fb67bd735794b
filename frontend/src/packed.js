// The packed Motion (GET /api/jobs/{id}/result?format=packed; the layout is described in
// backend/physanim/api/routes/packed.py) -> the same Motion object the JSON form gives, with
// plain arrays, so nothing downstream knows which form came over the wire. Pure.

export const PACKED_MEDIA_TYPE = 'application/vnd.physanim.motion-packed';
const MAGIC = 'PAM1';

export function unpackMotion(buffer) {
  const bytes = new Uint8Array(buffer);
  if (bytes.length < 8 || String.fromCharCode(...bytes.subarray(0, 4)) !== MAGIC) throw new Error('not a packed Motion (no PAM1 magic)');
  const length = new DataView(buffer).getUint32(4, true);
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(8, 8 + length)));
  const start = 8 + length;
  const little = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;
  const arrays = header.arrays.map((a) => {
    const Type = a.dtype === 'f8' ? Float64Array : Float32Array;
    let flat;
    if (little && (start + a.offset) % Type.BYTES_PER_ELEMENT === 0) {
      flat = new Type(buffer, start + a.offset, a.length);
    } else { // a big-endian machine (or an unaligned buffer) reads element by element
      const view = new DataView(buffer, start + a.offset);
      flat = new Type(a.length);
      for (let i = 0; i < a.length; i++) flat[i] = a.dtype === 'f8' ? view.getFloat64(i * 8, true) : view.getFloat32(i * 4, true);
    }
    return reshape(flat, a.shape);
  });
  const expand = (node) => {
    if (Array.isArray(node)) return node.map(expand);
    if (node && typeof node === 'object') {
      const keys = Object.keys(node);
      if (keys.length === 1 && keys[0] === '$array') return arrays[node.$array];
      return Object.fromEntries(keys.map((k) => [k, expand(node[k])]));
    }
    return node;
  };
  return expand(header.motion);
}

// A flat typed array -> nested plain arrays of the given shape ([n] or [n, k]).
function reshape(flat, shape) {
  if (shape.length <= 1) return Array.from(flat);
  const [n, k] = shape;
  const rows = new Array(n);
  for (let i = 0; i < n; i++) rows[i] = Array.from(flat.subarray(i * k, i * k + k));
  return rows;
}

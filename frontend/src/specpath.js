// Spec fields addressed by dotted paths ("end", "target.x", "phases.0.duration"), which is how
// a Motion's handles name the field they edit. Pure and immutable so commands can keep both
// the before and the after spec without copying by hand.

function parts(path) {
  if (typeof path !== 'string' || path === '') throw new Error(`bad spec path: ${JSON.stringify(path)}`);
  return path.split('.');
}

export function getPath(obj, path) {
  let node = obj;
  for (const key of parts(path)) {
    if (node === null || typeof node !== 'object' || !(key in node)) return undefined;
    node = node[key];
  }
  return node;
}

// Returns a new object with the field at `path` set; the input is left untouched.
// Missing intermediate objects are created (an array index creates an array).
export function setPath(obj, path, value) {
  const [key, ...rest] = parts(path);
  const base = Array.isArray(obj) ? [...obj] : { ...(obj ?? {}) };
  if (rest.length === 0) {
    base[key] = value;
  } else {
    const child = obj?.[key] ?? (/^\d+$/.test(rest[0]) ? [] : {});
    base[key] = setPath(child, rest.join('.'), value);
  }
  return base;
}

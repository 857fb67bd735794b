// A list editor's pieces, pure: the item an add button appends, and the line a collapsed item
// shows. Kept apart from form.js (the DOM) so node's test runner checks them.

import { defaultValue, variantOf } from './schemaform.js';

// The item appended to `list` of array node `node`: the item schema's defaults (for a union of
// item shapes, the picked shape's, by its tag value). What defaults cannot give a server would
// refuse: an empty required name becomes "<shape>_<n>" (unique in the list), an empty model name
// the list's last named model, else the first of `models`.
export function newItem(node, list = [], { variant = null, models = [] } = {}) {
  const items = node.items;
  let item;
  if (items.type === 'variant') {
    const v = items.variants.find((x) => x.value === variant) ?? items.variants[0];
    item = defaultValue({ ...v.node, required: true });
  } else {
    item = defaultValue({ ...items, required: true });
  }
  if (!item || typeof item !== 'object' || Array.isArray(item)) return item;
  if (item.name === '') {
    const taken = new Set(list.map((x) => x?.name));
    const stem = String(variant ?? (items.type === 'variant' ? items.variants[0].value : node.key)).replace(/[^A-Za-z0-9_]/g, '_');
    let n = list.length + 1;
    while (taken.has(`${stem}_${n}`)) n += 1;
    item.name = `${stem}_${n}`;
  }
  if (item.model === '' || (item.model === null && 'model' in item)) {
    const named = [...list].reverse().find((x) => typeof x?.model === 'string');
    item.model = named?.model ?? models[0] ?? '';
  }
  return item;
}

// "pose · hanging" / "figure · arm": what an item is, for its collapsed line.
export function itemSummary(node, value) {
  if (!value || typeof value !== 'object') return '';
  const shape = node?.type === 'variant' ? variantOf(node, value).value : null;
  const name = ['name', 'command', 'type', 'at'].map((k) => value[k]).find((v) => v !== undefined && v !== null && v !== shape);
  return [shape, name].filter((x) => x !== null && x !== undefined && x !== '').join(' · ');
}

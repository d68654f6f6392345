import { makeKey, rgbToHex, updateObject, type Channel, type ObjectEditResult, type ProjectDocument, type Vec3 } from '@flipbook3d/core';

/**
 * Sets one channel of object `id` as the animator sees it at screen time `time`: a channel
 * that has keys (and twist, which exists only as keys) gets a key there — the existing key's
 * value replaced, or a new smooth key (held for visibility) — so an animated value sticks;
 * a channel without keys changes the object's own value.
 */
export function editChannel(doc: ProjectDocument, id: string, channel: Channel, value: number[], time: number): ObjectEditResult {
  const o = doc.scene.objects.find((x) => x.id === id);
  if (!o) return { ok: false, message: `There is no object "${id}".` };
  const keys = o.tracks[channel];
  if (keys.length || channel === 'twist') {
    const existing = keys.find((k) => Math.abs(k.time - time) < 1e-6);
    const key = existing ? { ...existing, value } : makeKey(time, value, { interpolation: channel === 'visible' ? 'step' : 'smooth' });
    const others = keys.filter((k) => k !== existing);
    return updateObject(doc, id, { tracks: { ...o.tracks, [channel]: [...others, key].sort((a, b) => a.time - b.time) } });
  }
  switch (channel) {
    case 'visible':
      return updateObject(doc, id, { visible: value[0] >= 0.5 });
    case 'color':
      return updateObject(doc, id, { material: { ...o.material, color: rgbToHex(value as Vec3) } });
    default:
      return updateObject(doc, id, { transform: { ...o.transform, [channel]: value as Vec3 } });
  }
}

import type { CelLayerId, Frame, LayerSettings, ProjectDocument, Reference, Stroke } from './schema.ts';

/*
 * Pure document edits. Each returns a new document sharing every untouched part with the old
 * one (structural sharing), so undo can keep whole snapshots cheaply and caches keyed by object
 * identity (stroke outlines, thumbnails, autosaved frames) stay valid for what did not change.
 * Out-of-range indices are programmer errors and throw.
 */

function checkIndex(doc: ProjectDocument, index: number, what: string): void {
  if (!Number.isInteger(index) || index < 0 || index >= doc.frames.length) {
    throw new Error(`${what}: frame index ${index} is outside 0..${doc.frames.length - 1}`);
  }
}

/** Replaces frame `index` with `fn(frame)`. */
export function updateFrame(doc: ProjectDocument, index: number, fn: (frame: Frame) => Frame): ProjectDocument {
  checkIndex(doc, index, 'updateFrame');
  const frames = doc.frames.slice();
  frames[index] = fn(frames[index]);
  return { ...doc, frames };
}

/** Replaces the strokes of one cel with `fn(strokes)`. */
export function updateStrokes(
  doc: ProjectDocument,
  index: number,
  layer: CelLayerId,
  fn: (strokes: Stroke[]) => Stroke[],
): ProjectDocument {
  return updateFrame(doc, index, (f) => ({
    ...f,
    layers: { ...f.layers, [layer]: { ...f.layers[layer], strokes: fn(f.layers[layer].strokes) } },
  }));
}

/** Appends a stroke to the top of a cel. */
export function addStroke(doc: ProjectDocument, index: number, layer: CelLayerId, stroke: Stroke): ProjectDocument {
  return updateStrokes(doc, index, layer, (s) => [...s, stroke]);
}

/** Removes the strokes with the given ids from every cel of one frame; unchanged cels are kept as they were. */
export function removeStrokes(doc: ProjectDocument, index: number, ids: ReadonlySet<string>): ProjectDocument {
  checkIndex(doc, index, 'removeStrokes');
  const frame = doc.frames[index];
  const layers = { ...frame.layers };
  let changed = false;
  for (const layer of Object.keys(layers) as CelLayerId[]) {
    const kept = layers[layer].strokes.filter((s) => !ids.has(s.id));
    if (kept.length !== layers[layer].strokes.length) {
      layers[layer] = { ...layers[layer], strokes: kept };
      changed = true;
    }
  }
  return changed ? updateFrame(doc, index, (f) => ({ ...f, layers })) : doc;
}

/** Inserts `frame` so that it becomes frame `index` (0..length). */
export function insertFrame(doc: ProjectDocument, index: number, frame: Frame): ProjectDocument {
  if (!Number.isInteger(index) || index < 0 || index > doc.frames.length) {
    throw new Error(`insertFrame: index ${index} is outside 0..${doc.frames.length}`);
  }
  if (doc.frames.some((f) => f.id === frame.id)) throw new Error(`insertFrame: frame id "${frame.id}" is already used`);
  const frames = doc.frames.slice();
  frames.splice(index, 0, frame);
  return { ...doc, frames };
}

/** Inserts a copy of frame `index` (same drawing and hold, new id `newId`) right after it. */
export function duplicateFrame(doc: ProjectDocument, index: number, newId: string): ProjectDocument {
  checkIndex(doc, index, 'duplicateFrame');
  // Strokes are immutable, so the copy can share them; only the frame record is new.
  const copied = insertFrame(doc, index + 1, { ...doc.frames[index], id: newId });
  // The copy carries the drawing's pose too, so it stays posed.
  const pose = doc.scene.poses[doc.frames[index].id];
  return pose ? { ...copied, scene: { ...copied.scene, poses: { ...copied.scene.poses, [newId]: pose } } } : copied;
}

/** Deletes frame `index` and its pose. A project always keeps one frame, so deleting the last one is a no-op. */
export function deleteFrame(doc: ProjectDocument, index: number): ProjectDocument {
  checkIndex(doc, index, 'deleteFrame');
  if (doc.frames.length === 1) return doc;
  const frames = doc.frames.filter((_, i) => i !== index);
  const id = doc.frames[index].id;
  if (!(id in doc.scene.poses)) return { ...doc, frames };
  // A pose naming a frame that is gone would make the project fail to load.
  const { [id]: _gone, ...poses } = doc.scene.poses;
  return { ...doc, frames, scene: { ...doc.scene, poses } };
}

/** Moves frame `from` so that it ends up at index `to`. */
export function moveFrame(doc: ProjectDocument, from: number, to: number): ProjectDocument {
  checkIndex(doc, from, 'moveFrame');
  checkIndex(doc, to, 'moveFrame');
  if (from === to) return doc;
  const frames = doc.frames.slice();
  const [f] = frames.splice(from, 1);
  frames.splice(to, 0, f);
  return { ...doc, frames };
}

/** Sets a frame's exposure (frames of screen time, a whole number of at least 1). */
export function setHold(doc: ProjectDocument, index: number, hold: number): ProjectDocument {
  if (!Number.isInteger(hold) || hold < 1) throw new Error(`setHold: hold must be a whole number of at least 1, got ${hold}`);
  return updateFrame(doc, index, (f) => (f.hold === hold ? f : { ...f, hold }));
}

/** Changes a cel layer's visibility or lock. */
export function setLayerSettings(doc: ProjectDocument, layer: CelLayerId, patch: Partial<LayerSettings>): ProjectDocument {
  return { ...doc, layerSettings: { ...doc.layerSettings, [layer]: { ...doc.layerSettings[layer], ...patch } } };
}

/** Sets or clears the reference layer. */
export function setReference(doc: ProjectDocument, reference: Reference | null): ProjectDocument {
  return { ...doc, reference };
}

/** Sets the scene's frame rate (1..120 fps). */
export function setFps(doc: ProjectDocument, fps: number): ProjectDocument {
  if (!(fps >= 1 && fps <= 120)) throw new Error(`setFps: fps must be from 1 to 120, got ${fps}`);
  return { ...doc, scene: { ...doc.scene, fps } };
}

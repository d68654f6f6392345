import { eulerXYZFromQuat } from '../math/mat4.ts';
import { quatFromTo } from '../math/quat.ts';
import { add, anyPerpendicular, direction, distance, length, scale, sub, type Vec3 } from '../math/vec3.ts';
import { CHANNELS, emptyTracks, type Channel, type Key, type SceneObject, type Shape } from './objectSchema.ts';
import { objectProblems } from './objectProblems.ts';
import type { ProjectDocument } from './schema.ts';

/** An object edit's outcome: the new document, or why it was refused (a sentence). */
export type ObjectEditResult = { ok: true; document: ProjectDocument } | { ok: false; message: string };

const round = (v: number) => Math.round(v * 1e6) / 1e6 || 0;

/** A new object at the origin with no parent, keys or rotation, in a mid grey. */
export function makeObject(id: string, name: string, shape: Shape): SceneObject {
  return {
    id,
    name,
    parent: null,
    transform: { position: [0, 0, 0], rotation: [0, 0, 0], scale: [1, 1, 1] },
    material: { color: '#b0b4bc', opacity: 1, texture: null },
    visible: true,
    shape,
    tracks: emptyTracks(),
  };
}

/** Runs the objects' checks on an edited document, refusing the edit with the first problem. */
function checked(doc: ProjectDocument): ObjectEditResult {
  const problems = objectProblems({ ...doc.scene, segmentIds: new Set(doc.scene.skeleton.segments.map((s) => s.id)) });
  if (problems.length) return { ok: false, message: `That change was refused: ${problems[0].path.join('.')}: ${problems[0].message}.` };
  return { ok: true, document: doc };
}

const withObjects = (doc: ProjectDocument, objects: SceneObject[]): ProjectDocument => ({ ...doc, scene: { ...doc.scene, objects } });

/** Adds an object (refused for a duplicate id or a parent that does not exist). */
export function addObject(doc: ProjectDocument, object: SceneObject): ObjectEditResult {
  return checked(withObjects(doc, [...doc.scene.objects, object]));
}

/** Changes fields of object `id` (refused for an unknown id, a loop of parents, or bad keys). */
export function updateObject(doc: ProjectDocument, id: string, patch: Partial<Omit<SceneObject, 'id'>>): ObjectEditResult {
  if (!doc.scene.objects.some((o) => o.id === id)) return { ok: false, message: `There is no object "${id}".` };
  return checked(withObjects(doc, doc.scene.objects.map((o) => (o.id === id ? { ...o, ...patch } : o))));
}

/**
 * Deletes object `id`. Its children hang from its own parent instead, keeping their transforms
 * (they move by its transform). A render camera that is deleted falls back to the drawing camera.
 */
export function removeObject(doc: ProjectDocument, id: string): ObjectEditResult {
  const gone = doc.scene.objects.find((o) => o.id === id);
  if (!gone) return { ok: false, message: `There is no object "${id}".` };
  const objects = doc.scene.objects.filter((o) => o.id !== id).map((o) => (o.parent?.kind === 'object' && o.parent.id === id ? { ...o, parent: gone.parent } : o));
  const renderCamera = doc.scene.renderCamera === id ? null : doc.scene.renderCamera;
  return checked({ ...doc, scene: { ...doc.scene, objects, renderCamera } });
}

/**
 * Sets a key on one channel of object `id`: replaces a key at the same time (within 1e-6
 * frames) or inserts it in time order. Refused for a value of the wrong size.
 */
export function setKey(doc: ProjectDocument, id: string, channel: Channel, key: Key): ObjectEditResult {
  const o = doc.scene.objects.find((x) => x.id === id);
  if (!o) return { ok: false, message: `There is no object "${id}".` };
  if (key.value.length !== CHANNELS[channel]) return { ok: false, message: `A ${channel} key holds ${CHANNELS[channel]} numbers.` };
  const keys = o.tracks[channel].filter((k) => Math.abs(k.time - key.time) > 1e-6);
  keys.push(key);
  keys.sort((a, b) => a.time - b.time);
  return updateObject(doc, id, { tracks: { ...o.tracks, [channel]: keys } });
}

/** Removes the key at `time` (within 1e-6 frames) from one channel of object `id`; no key there is no change. */
export function removeKey(doc: ProjectDocument, id: string, channel: Channel, time: number): ObjectEditResult {
  const o = doc.scene.objects.find((x) => x.id === id);
  if (!o) return { ok: false, message: `There is no object "${id}".` };
  return updateObject(doc, id, { tracks: { ...o.tracks, [channel]: o.tracks[channel].filter((k) => Math.abs(k.time - time) > 1e-6) } });
}

/**
 * Snaps object `id` onto segment `segmentId` in the rest pose and hooks it to the segment: a
 * cylinder, capsule or cone spans it (centred, axis along it, length = the segment's — a
 * capsule's caps then round off both joints), a box gets the segment's length as its height,
 * other objects move to its middle. `radius` (metres) resizes a round solid. The object's own
 * keys are kept; its twist about the segment starts at 0.
 */
export function snapToSegment(doc: ProjectDocument, id: string, segmentId: string, radius?: number): ObjectEditResult {
  const o = doc.scene.objects.find((x) => x.id === id);
  const seg = doc.scene.skeleton.segments.find((s) => s.id === segmentId);
  if (!o) return { ok: false, message: `There is no object "${id}".` };
  if (!seg) return { ok: false, message: `There is no segment "${segmentId}".` };
  const rest = new Map(doc.scene.skeleton.points.map((p) => [p.id, p.rest]));
  const a = rest.get(seg.a)!;
  const b = rest.get(seg.b)!;
  const len = distance(a, b);
  const dir = direction(a, b);
  const rotation = eulerXYZFromQuat(quatFromTo([0, 1, 0], dir, anyPerpendicular([0, 1, 0]))).map(round) as Vec3;
  const position = scale(add(a, b), 0.5).map(round) as Vec3;
  let shape = o.shape;
  if (shape.kind === 'cylinder' || shape.kind === 'capsule' || shape.kind === 'cone') shape = { ...shape, length: len, radius: radius ?? shape.radius };
  else if (shape.kind === 'box') shape = { ...shape, size: [shape.size[0], len, shape.size[2]] };
  else if (shape.kind === 'sphere' && radius !== undefined) shape = { ...shape, radius };
  return updateObject(doc, id, { parent: { kind: 'segment', id: segmentId }, transform: { ...o.transform, position, rotation }, shape });
}

/**
 * Moves object `id` onto skeleton point `pointId` (rest pose) and hooks it to a segment that
 * ends there, so it follows the point — the one whose other end is nearest the skeleton's first
 * point, which for a figure built out from the hips is the limb leading to it (a hand rides the
 * forearm). A
 * point with no segment leaves the object hanging from the world, just moved.
 */
export function snapToPoint(doc: ProjectDocument, id: string, pointId: string): ObjectEditResult {
  const o = doc.scene.objects.find((x) => x.id === id);
  const point = doc.scene.skeleton.points.find((p) => p.id === pointId);
  if (!o) return { ok: false, message: `There is no object "${id}".` };
  if (!point) return { ok: false, message: `There is no point "${pointId}".` };
  const rest = new Map(doc.scene.skeleton.points.map((p) => [p.id, p.rest]));
  const origin = doc.scene.skeleton.points[0].rest;
  const touching = doc.scene.skeleton.segments.filter((s) => s.a === pointId || s.b === pointId);
  // The segment coming in from the body: its other end is nearest the skeleton's first point.
  touching.sort((s, t) => length(sub(rest.get(s.a === pointId ? s.b : s.a)!, origin)) - length(sub(rest.get(t.a === pointId ? t.b : t.a)!, origin)));
  const parent = touching.length ? { kind: 'segment' as const, id: touching[0].id } : null;
  return updateObject(doc, id, { parent, transform: { ...o.transform, position: point.rest.map(round) as Vec3 } });
}

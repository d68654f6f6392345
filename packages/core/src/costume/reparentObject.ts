import { makeKey, sampleTrack } from '../animation/sampleTrack.ts';
import { sceneSampler } from '../animation/sceneSampler.ts';
import { removeObject, updateObject, type ObjectEditResult } from '../document/objectEdits.ts';
import type { Key, ObjectParent, ObjectTransform, SceneObject, Track } from '../document/objectSchema.ts';
import type { ProjectDocument } from '../document/schema.ts';
import { eulerXYZFromQuat, mat4Decompose, mat4InvertAffine, mat4Multiply, type Mat4 } from '../math/mat4.ts';
import type { Vec3 } from '../math/vec3.ts';

/** The transform channels a re-parent rewrites; visibility, colour and twist are not placements. */
const PLACEMENT = ['position', 'rotation', 'scale'] as const;
type Placement = (typeof PLACEMENT)[number];

/**
 * The local transform that puts an object at world matrix `world` under a parent whose world
 * matrix is `parentWorld`: L = P⁻¹ · W, split into position, Euler XYZ rotation (degrees) and
 * scale. Exact (rebuilding gives `world` back) unless P⁻¹ · W has shear, which only an unevenly
 * scaled parent of a turned child produces and no position/rotation/scale can hold. Throws for a
 * parent scaled to zero (no local transform can undo that).
 */
export function localTransformFor(parentWorld: Mat4, world: Mat4): ObjectTransform {
  const d = mat4Decompose(mat4Multiply(mat4InvertAffine(parentWorld), world));
  return { position: d.translation, rotation: eulerXYZFromQuat(d.rotation), scale: d.scale };
}

/**
 * The same Euler angles as `angles` (degrees), each moved by whole turns to lie nearest `near`, so
 * keys inbetween the short way (or keep an old spin when `near` carries it).
 */
export function nearestTurns(angles: Vec3, near: Vec3): Vec3 {
  return angles.map((a, k) => a + 360 * Math.round((near[k] - a) / 360)) as Vec3;
}

const sameParent = (a: ObjectParent, b: ObjectParent) => (a === null ? b === null : b !== null && a.kind === b.kind && a.id === b.id);

/**
 * Hangs object `id` from `parent` (null: the world; an object: a group or any other; a segment:
 * the segment hookup) without moving it: at screen time `time` its world matrix stays what it
 * was, to rounding (1e-9 in the tests), by giving it the local transform P_new⁻¹ · W_old
 * ({@link localTransformFor}), P_new being the new parent's world matrix at that time as the
 * scene sampler computes it (for a segment, with the object's own twist).
 *
 * Keys: each existing position, rotation or scale key at time τ is re-expressed relative to the
 * new parent at τ, so the object is where it was at every key time too — wholly when all three
 * channels are keyed at τ, and in that channel's part otherwise (an unkeyed channel holds one
 * value, the one right at `time`; a position key alone keeps the object's origin in place). A
 * keyed channel without a key at `time` gets one there (shaped like its neighbour before, else
 * after), since an inbetween of re-expressed keys would not in general land where the object
 * was. Rotation keys are moved by whole turns to keep their old steps (a spin stays a spin).
 * Visibility, colour and twist keys are kept as they are.
 *
 * Refused like {@link updateObject} (an unknown object or parent, a loop of parents), and for a
 * parent scaled to zero at a time the object must be placed.
 */
export function reparentObject(doc: ProjectDocument, id: string, parent: ObjectParent, time: number): ObjectEditResult {
  const o = doc.scene.objects.find((x) => x.id === id);
  if (!o) return { ok: false, message: `There is no object "${id}".` };
  if (sameParent(o.parent, parent)) return { ok: true, document: doc };
  // The new parent's world matrix over time: the object under it with an identity local transform.
  const still: Partial<SceneObject> = { parent, transform: { position: [0, 0, 0], rotation: [0, 0, 0], scale: [1, 1, 1] }, tracks: { ...o.tracks, position: [], rotation: [], scale: [] } };
  const probe = updateObject(doc, id, still);
  if (!probe.ok) return probe;
  const before = sceneSampler(doc);
  const under = sceneSampler(probe.document);
  const localAt = (t: number): ObjectTransform => localTransformFor(under.sample(t).byId.get(id)!.world, before.sample(t).byId.get(id)!.world);

  let now: ObjectTransform;
  const tracks = { ...o.tracks };
  try {
    now = localAt(time);
    for (const c of PLACEMENT) if (o.tracks[c].length) tracks[c] = reexpressed(o.tracks[c], c, time, now, localAt);
  } catch (e) {
    // mat4InvertAffine's refusal of a singular parent; anything else is a bug to surface.
    if (!(e instanceof Error && e.message.startsWith('mat4InvertAffine'))) throw e;
    return { ok: false, message: 'That parent is scaled to zero, so nothing hung from it can stay where it is.' };
  }
  const transform: ObjectTransform = { ...now, rotation: nearestTurns(now.rotation, o.transform.rotation) };
  return updateObject(doc, id, { parent, transform, tracks });
}

/**
 * Deletes object `id` as {@link removeObject} does — its children then hang from its parent —
 * but without moving them: each child is first re-parented there with {@link reparentObject}
 * at screen time `time`, keys and all.
 */
export function removeObjectInPlace(doc: ProjectDocument, id: string, time: number): ObjectEditResult {
  const gone = doc.scene.objects.find((o) => o.id === id);
  if (!gone) return { ok: false, message: `There is no object "${id}".` };
  let d = doc;
  for (const child of doc.scene.objects) {
    if (child.parent?.kind !== 'object' || child.parent.id !== id) continue;
    const r = reparentObject(d, child.id, gone.parent, time);
    if (!r.ok) return r;
    d = r.document;
  }
  return removeObject(d, id);
}

/** One placement channel's keys re-expressed at their own times, plus a key at `time` if it had none there. */
function reexpressed(track: Track, channel: Placement, time: number, now: ObjectTransform, localAt: (t: number) => ObjectTransform): Track {
  const keys: Key[] = track.map((k) => ({ ...k, value: [...localAt(k.time)[channel]] }));
  if (!track.some((k) => Math.abs(k.time - time) < 1e-6)) {
    const before = [...track].reverse().find((k) => k.time < time);
    const { time: _t, value: _v, ...shape } = before ?? track.find((k) => k.time > time)!;
    keys.push(makeKey(time, [...now[channel]], shape));
    keys.sort((a, b) => a.time - b.time);
  }
  if (channel === 'rotation') {
    // Keep each step the old curve took between neighbouring keys.
    let prevNew: Vec3 | null = null;
    let prevOld: Vec3 | null = null;
    for (const k of keys) {
      const was = sampleTrack(track, k.time) as Vec3;
      const near: Vec3 = prevNew && prevOld ? (prevNew.map((p, i) => p + was[i] - prevOld![i]) as Vec3) : was;
      k.value = nearestTurns(k.value as Vec3, near);
      prevNew = k.value as Vec3;
      prevOld = was;
    }
  }
  return keys;
}

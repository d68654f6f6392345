import { distance, isFiniteVec, type WorldPoint } from '../math/vec3.ts';
import { mirrorDirection, mirrorPoint, planeDistance, projectOntoPlane } from '../skeleton/mirror.ts';
import type { Plane } from '../skeleton/skeleton.ts';
import { skeletonProblems, type SkeletonProblemReason } from './sceneProblems.ts';
import type { DocumentPose, DocumentRigidGroup, DocumentSkeleton, ProjectDocument, SkeletonPoint } from './schema.ts';

/*
 * Pure skeleton edits. Each returns a new document, or a refusal naming why — never a document
 * whose skeleton is invalid: every result passes `skeletonProblems` before it is returned.
 */

/** Why an edit was refused: a skeleton problem it would cause, or a bad request. */
export type SkeletonEditReason = SkeletonProblemReason | 'empty name' | 'non-finite position' | 'nothing to mirror' | 'not a rigid body';

/**
 * An edit's outcome. `message` is a sentence fit for a toast; so is `note`, what an accepted edit
 * did beyond the skeleton (costume pieces it let go of).
 */
export type SkeletonEditResult =
  | { ok: true; document: ProjectDocument; note?: string }
  | { ok: false; reason: SkeletonEditReason; message: string };

/** One end of a segment being drawn: an existing point, or a new point at a position. */
export type SegmentEnd = { point: string } | { at: WorldPoint; id: string; name?: string };

/** Two points closer than this are treated as one when mirroring (on the mirror plane). */
const ON_PLANE = 1e-6;

const refuse = (reason: SkeletonEditReason, message: string): SkeletonEditResult => ({ ok: false, reason, message });

function pointById(skeleton: DocumentSkeleton, id: string): SkeletonPoint | undefined {
  return skeleton.points.find((p) => p.id === id);
}

/** "knee" for messages; the id when a point has no entry (which validation then reports). */
const nameOf = (skeleton: DocumentSkeleton, id: string) => pointById(skeleton, id)?.name ?? id;

/**
 * Checks the edited skeleton and builds the document: the specific refusal for the first
 * problem, with point names rather than ids in the message.
 */
function commit(doc: ProjectDocument, skeleton: DocumentSkeleton, poses = doc.scene.poses): SkeletonEditResult {
  const [problem] = skeletonProblems(skeleton);
  if (problem) {
    // Paths are ['skeleton', 'points' | 'segments', index, ...].
    const index = problem.path[2] as number;
    const seg = problem.path[1] === 'segments' ? skeleton.segments[index] : undefined;
    const pair = seg ? `"${nameOf(skeleton, seg.a)}" and "${nameOf(skeleton, seg.b)}"` : '';
    const messages: Partial<Record<SkeletonProblemReason, string>> = {
      'zero-length segment': `A segment needs two different places: ${pair} would be at the same spot.`,
      'duplicate segment': `${pair} are already joined by a segment.`,
      'same point': 'A segment needs two different points.',
      'duplicate name': `Another point is already called "${problem.path[1] === 'points' ? skeleton.points[index].name : ''}".`,
    };
    return refuse(problem.reason, messages[problem.reason] ?? `The skeleton would be invalid: ${problem.path.join('.')}: ${problem.message}.`);
  }
  const { objects, note } = letGoOfRemovedSegments(doc.scene.objects, skeleton);
  return { ok: true, document: { ...doc, scene: { ...doc.scene, skeleton, poses, objects } }, ...(note ? { note } : {}) };
}

/**
 * `objects` with those hung from a segment `skeleton` no longer has hung from the world instead,
 * where they stand at rest (a segment hookup's transform is in the rest pose's world space, so it
 * is kept as it is). Left hanging, the project could not be opened again: a deleted forearm took
 * the autosave with it.
 */
function letGoOfRemovedSegments(objects: ProjectDocument['scene']['objects'], skeleton: DocumentSkeleton): { objects: ProjectDocument['scene']['objects']; note: string | null } {
  const segments = new Set(skeleton.segments.map((seg) => seg.id));
  const orphans = objects.filter((o) => o.parent?.kind === 'segment' && !segments.has(o.parent.id));
  if (!orphans.length) return { objects, note: null };
  const names = orphans.map((o) => `"${o.name}"`);
  const listed = names.length > 3 ? `${names.slice(0, 3).join(', ')} and ${names.length - 3} more` : names.join(', ');
  const one = orphans.length === 1;
  return {
    objects: objects.map((o) => (orphans.includes(o) ? { ...o, parent: null } : o)),
    note: `${one ? 'The costume piece' : `${orphans.length} costume pieces`} ${listed} ${one ? 'was' : 'were'} on a segment that is gone and now ${one ? 'stands' : 'stand'} in the world where ${one ? 'it was' : 'they were'} at rest (Undo puts ${one ? 'it' : 'them'} back).`,
  };
}

/** The first unused name of the form `point 1`, `point 2`, ... */
export function nextPointName(skeleton: DocumentSkeleton, stem = 'point'): string {
  const names = new Set(skeleton.points.map((p) => p.name));
  for (let k = 1; ; k++) if (!names.has(`${stem} ${k}`)) return `${stem} ${k}`;
}

/** Adds an unconnected point (named `point N` unless a name is given). */
export function addPoint(doc: ProjectDocument, point: { id: string; rest: WorldPoint; name?: string }): SkeletonEditResult {
  if (!isFiniteVec(point.rest)) return refuse('non-finite position', 'A point needs a finite position.');
  const skeleton = doc.scene.skeleton;
  const name = point.name?.trim() ?? nextPointName(skeleton);
  if (!name) return refuse('empty name', 'A point needs a name.');
  return commit(doc, { ...skeleton, points: [...skeleton.points, { id: point.id, name, rest: [...point.rest], lock: null }] });
}

/** Adds segment `id` between two existing points. */
export function addSegment(doc: ProjectDocument, segment: { id: string; a: string; b: string }): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  for (const end of [segment.a, segment.b]) {
    if (!pointById(skeleton, end)) return refuse('unknown point', `There is no point "${end}".`);
  }
  return commit(doc, { ...skeleton, segments: [...skeleton.segments, { ...segment }] });
}

/**
 * The draw tool's one undoable step: a segment from `from` to `to`, creating whichever ends are
 * new points. Refused whole (no stray points left behind) if the segment would be invalid.
 */
export function drawSegment(doc: ProjectDocument, from: SegmentEnd, to: SegmentEnd, segmentId: string): SkeletonEditResult {
  let skeleton = doc.scene.skeleton;
  const ids: string[] = [];
  for (const end of [from, to]) {
    if ('point' in end) {
      if (!pointById(skeleton, end.point)) return refuse('unknown point', `There is no point "${end.point}".`);
      ids.push(end.point);
      continue;
    }
    if (!isFiniteVec(end.at)) return refuse('non-finite position', 'A point needs a finite position.');
    const name = end.name?.trim() || nextPointName(skeleton);
    skeleton = { ...skeleton, points: [...skeleton.points, { id: end.id, name, rest: [...end.at], lock: null }] };
    ids.push(end.id);
  }
  return commit(doc, { ...skeleton, segments: [...skeleton.segments, { id: segmentId, a: ids[0], b: ids[1] }] });
}

/**
 * Moves a point's rest position. A plane-locked point stays on its plane: `rest` is projected
 * onto it. Refused when a segment touching the point would become zero length.
 */
export function movePoint(doc: ProjectDocument, id: string, rest: WorldPoint): SkeletonEditResult {
  if (!isFiniteVec(rest)) return refuse('non-finite position', 'A point needs a finite position.');
  const skeleton = doc.scene.skeleton;
  const point = pointById(skeleton, id);
  if (!point) return refuse('unknown point', `There is no point "${id}".`);
  const at = point.lock ? projectOntoPlane(point.lock, rest) : [...rest] as WorldPoint;
  if (at.every((v, i) => v === point.rest[i])) return { ok: true, document: doc };
  return commit(doc, { ...skeleton, points: skeleton.points.map((p) => (p.id === id ? { ...p, rest: at } : p)) });
}

/** Renames a point; names are trimmed, must be non-empty and unique. */
export function renamePoint(doc: ProjectDocument, id: string, name: string): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const point = pointById(skeleton, id);
  if (!point) return refuse('unknown point', `There is no point "${id}".`);
  const trimmed = name.trim();
  if (!trimmed) return refuse('empty name', 'A point needs a name.');
  if (trimmed === point.name) return { ok: true, document: doc };
  return commit(doc, { ...skeleton, points: skeleton.points.map((p) => (p.id === id ? { ...p, name: trimmed } : p)) });
}

/** Poses without the given points and segments. */
function prunePoses(poses: Record<string, DocumentPose>, points: ReadonlySet<string>, segments: ReadonlySet<string>): Record<string, DocumentPose> {
  if (!points.size && !segments.size) return poses;
  const without = <T>(r: Record<string, T>, drop: ReadonlySet<string>) => Object.fromEntries(Object.entries(r).filter(([k]) => !drop.has(k)));
  return Object.fromEntries(
    Object.entries(poses).map(([frame, pose]) => [
      frame,
      { ...pose, targets: without(pose.targets, points), pins: without(pose.pins, points), positions: without(pose.positions, points), flips: without(pose.flips, segments) },
    ]),
  );
}

/** Deletes points and every segment touching them, and their entries in every pose. */
export function deletePoints(doc: ProjectDocument, ids: ReadonlySet<string>): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const unknown = [...ids].find((id) => !pointById(skeleton, id));
  if (unknown !== undefined) return refuse('unknown point', `There is no point "${unknown}".`);
  const gone = skeleton.segments.filter((s) => ids.has(s.a) || ids.has(s.b));
  const segments = skeleton.segments.filter((s) => !(ids.has(s.a) || ids.has(s.b)));
  return commit(
    doc,
    // Rigid groups are kept as they are: what no longer resolves is dropped when the skeleton is built.
    { ...skeleton, points: skeleton.points.filter((p) => !ids.has(p.id)), segments },
    prunePoses(doc.scene.poses, ids, new Set(gone.map((s) => s.id))),
  );
}

/** Deletes segments (their points stay) and their flips in every pose. */
export function deleteSegments(doc: ProjectDocument, ids: ReadonlySet<string>): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const unknown = [...ids].find((id) => !skeleton.segments.some((s) => s.id === id));
  if (unknown !== undefined) return refuse('unknown segment', `There is no segment "${unknown}".`);
  return commit(doc, { ...skeleton, segments: skeleton.segments.filter((s) => !ids.has(s.id)) }, prunePoses(doc.scene.poses, new Set(), ids));
}

/**
 * Plane-locks points (the thesis' plane-lock: confined to the plane in every frame). Each point
 * is moved onto the plane (projected) if it is not on it already; refused if that would make a
 * segment zero length.
 */
export function lockPoints(doc: ProjectDocument, ids: ReadonlySet<string>, plane: Plane): SkeletonEditResult {
  if (!isFiniteVec([...plane.point, ...plane.normal]) || plane.normal.every((v) => v === 0)) {
    return refuse('non-finite position', 'A lock plane needs a finite point and a non-zero normal.');
  }
  const skeleton = doc.scene.skeleton;
  const unknown = [...ids].find((id) => !pointById(skeleton, id));
  if (unknown !== undefined) return refuse('unknown point', `There is no point "${unknown}".`);
  const lock = { point: [...plane.point] as WorldPoint, normal: [...plane.normal] as WorldPoint };
  return commit(doc, {
    ...skeleton,
    points: skeleton.points.map((p) => (ids.has(p.id) ? { ...p, rest: projectOntoPlane(lock, p.rest), lock } : p)),
  });
}

/** Removes the plane-lock of points. */
export function unlockPoints(doc: ProjectDocument, ids: ReadonlySet<string>): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const unknown = [...ids].find((id) => !pointById(skeleton, id));
  if (unknown !== undefined) return refuse('unknown point', `There is no point "${unknown}".`);
  if (!skeleton.points.some((p) => ids.has(p.id) && p.lock)) return { ok: true, document: doc };
  return commit(doc, { ...skeleton, points: skeleton.points.map((p) => (ids.has(p.id) ? { ...p, lock: null } : p)) });
}

/** `leftKnee` -> `rightKnee`, `Right Arm` -> `Left Arm`; null when the name has no side. */
export function mirroredName(name: string): string | null {
  const swapped = name.replace(/left|right/gi, (w) => {
    const to = w.toLowerCase() === 'left' ? 'right' : 'left';
    if (w === w.toUpperCase()) return to.toUpperCase();
    if (w[0] === w[0].toUpperCase()) return to[0].toUpperCase() + to.slice(1);
    return to;
  });
  return swapped === name ? null : swapped;
}

/**
 * Mirrors a selection across a plane, for symmetry: each selected point off the plane gets a
 * mirrored copy (side words swapped in its name, its lock mirrored too); points on the plane
 * are shared, not copied. Segments from a selected point to a selected or on-plane point are
 * copied between the images, and so are rigid groups all of whose points have one. `newId`
 * supplies ids for the copies.
 */
export function mirrorPoints(doc: ProjectDocument, ids: ReadonlySet<string>, plane: Plane, newId: () => string): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const unknown = [...ids].find((id) => !pointById(skeleton, id));
  if (unknown !== undefined) return refuse('unknown point', `There is no point "${unknown}".`);
  const onPlane = (p: SkeletonPoint) => Math.abs(planeDistance(plane, p.rest)) < ON_PLANE;
  const image = new Map<string, string>();
  for (const p of skeleton.points) if (onPlane(p)) image.set(p.id, p.id);
  const names = new Set(skeleton.points.map((p) => p.name));
  const added: SkeletonPoint[] = [];
  for (const p of skeleton.points) {
    if (!ids.has(p.id) || onPlane(p)) continue;
    let name = mirroredName(p.name) ?? `${p.name} mirror`;
    for (let k = 2; names.has(name); k++) name = `${mirroredName(p.name) ?? `${p.name} mirror`} ${k}`;
    names.add(name);
    const id = newId();
    image.set(p.id, id);
    const lock = p.lock ? { point: mirrorPoint(plane, p.lock.point), normal: mirrorDirection(plane, p.lock.normal) } : null;
    added.push({ id, name, rest: mirrorPoint(plane, p.rest), lock });
  }
  if (!added.length) return refuse('nothing to mirror', 'Select points off the mirror plane to mirror them.');
  // A segment is copied when both ends have an image and at least one end is a new copy.
  const copies = skeleton.segments
    .filter((s) => image.has(s.a) && image.has(s.b) && (image.get(s.a) !== s.a || image.get(s.b) !== s.b))
    .map((s) => ({ id: newId(), a: image.get(s.a)!, b: image.get(s.b)! }));
  // A rigid body whose points all have images, one of them new, moves as one on the other side too.
  const pointsOf = (g: DocumentRigidGroup) => [g.joint, ...g.segments.flat()];
  const bodies = (skeleton.rigidGroups ?? [])
    .filter((g) => pointsOf(g).every((id) => image.has(id)) && pointsOf(g).some((id) => image.get(id) !== id))
    .map((g) => ({ joint: image.get(g.joint)!, segments: g.segments.map(([a, b]): [string, string] => [image.get(a)!, image.get(b)!]) }));
  return commit(doc, {
    ...skeleton,
    points: [...skeleton.points, ...added],
    segments: [...skeleton.segments, ...copies],
    ...(bodies.length ? { rigidGroups: [...(skeleton.rigidGroups ?? []), ...bodies] } : {}),
  });
}

/**
 * Makes segments one rigid body (see {@link DocumentRigidGroup}): the sequence solve then chooses
 * their toward/away states together. They must be two or more and meet at one point; a body
 * already at that point that shares one of them is merged into the new one, so a hand can be
 * grown a knuckle at a time.
 */
export function makeRigidGroup(doc: ProjectDocument, segmentIds: ReadonlySet<string>): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const unknown = [...segmentIds].find((id) => !skeleton.segments.some((s) => s.id === id));
  if (unknown !== undefined) return refuse('unknown segment', `There is no segment "${unknown}".`);
  const segments = skeleton.segments.filter((s) => segmentIds.has(s.id));
  const shared = segments.length > 1 ? [segments[0].a, segments[0].b].filter((p) => segments.every((s) => s.a === p || s.b === p)) : [];
  if (shared.length !== 1) return refuse('not a rigid body', 'Select two or more segments that meet at one point to make them a rigid body.');
  const joint = shared[0];
  const far = new Set(segments.map((s) => (s.a === joint ? s.b : s.a)));
  const others: DocumentRigidGroup[] = [];
  for (const g of skeleton.rigidGroups ?? []) {
    if (g.joint === joint && g.segments.some((pair) => pair.some((p) => p !== joint && far.has(p)))) {
      for (const pair of g.segments) for (const p of pair) if (p !== joint) far.add(p);
    } else others.push(g);
  }
  const body: DocumentRigidGroup = { joint, segments: [...far].map((p): [string, string] => [joint, p]) };
  return commit(doc, { ...skeleton, rigidGroups: [...others, body] });
}

/** Removes rigid body `index` of `skeleton.rigidGroups`: its segments are solved one by one again. */
export function removeRigidGroup(doc: ProjectDocument, index: number): SkeletonEditResult {
  const skeleton = doc.scene.skeleton;
  const groups = skeleton.rigidGroups ?? [];
  if (!(index >= 0 && index < groups.length)) return refuse('not a rigid body', `There is no rigid body ${index + 1}.`);
  const rest = groups.filter((_, i) => i !== index);
  const { rigidGroups: _, ...without } = skeleton;
  return commit(doc, rest.length ? { ...skeleton, rigidGroups: rest } : without);
}

/**
 * Replaces the whole skeleton (a template, an imported BVH skeleton). Poses are dropped, since
 * they refer to the old points. Refused, with the first problem, if the skeleton is invalid.
 */
export function replaceSkeleton(doc: ProjectDocument, skeleton: DocumentSkeleton): SkeletonEditResult {
  return commit(doc, skeleton, {});
}

/** Length of a segment at rest, in metres; for the skeleton panel. */
export function segmentRestLength(skeleton: DocumentSkeleton, segmentId: string): number {
  const s = skeleton.segments.find((x) => x.id === segmentId);
  if (!s) throw new Error(`segmentRestLength: no segment "${segmentId}"`);
  const a = pointById(skeleton, s.a);
  const b = pointById(skeleton, s.b);
  if (!a || !b) throw new Error(`segmentRestLength: segment "${segmentId}" names an unknown point`);
  return distance(a.rest, b.rest);
}

import type { RigidGroup } from '../skeleton/rigidGroups.ts';
import type { JointId, SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import { distance } from '../math/vec3.ts';
import type { DocumentRigidGroup, DocumentSkeleton } from './schema.ts';

/** Core's solver skeleton built from the document's, with the maps between string ids and indices. */
export interface SkeletonView {
  skeleton: Skeleton;
  /** Document point id of each joint, by joint index. */
  pointIds: string[];
  /** Document segment id of each segment, by segment index. */
  segmentIds: string[];
  /** Joint index by document point id. */
  jointOf: Map<string, JointId>;
  /** Segment index by document segment id. */
  segmentOf: Map<string, SegmentId>;
  /** The document's rigid groups that still resolve, in joint and segment indices (see {@link resolveRigidGroups}). */
  rigidGroups: RigidGroup[];
}

/**
 * Converts a validated document skeleton into core's {@link Skeleton}: joints in point order,
 * named by point name, with rest positions, plane locks and segment lengths from the rest pose,
 * and its rigid groups as far as they still resolve. Throws on a segment naming an unknown point
 * id — a validated document has none.
 */
export function documentSkeleton(skeleton: DocumentSkeleton): SkeletonView {
  const jointOf = new Map<string, JointId>();
  skeleton.points.forEach((p, i) => jointOf.set(p.id, i));
  const joint = (id: string): JointId => {
    const j = jointOf.get(id);
    if (j === undefined) throw new Error(`documentSkeleton: segment names unknown point id "${id}"`);
    return j;
  };
  const joints = skeleton.points.map((p) => ({
    name: p.name,
    rest: [...p.rest] as [number, number, number],
    ...(p.lock ? { lock: { point: [...p.lock.point] as [number, number, number], normal: [...p.lock.normal] as [number, number, number] } } : {}),
  }));
  const segments = skeleton.segments.map((s) => {
    const a = joint(s.a);
    const b = joint(s.b);
    return { a, b, length: distance(joints[a].rest, joints[b].rest) };
  });
  return {
    skeleton: { joints, segments },
    pointIds: skeleton.points.map((p) => p.id),
    segmentIds: skeleton.segments.map((s) => s.id),
    jointOf,
    segmentOf: new Map(skeleton.segments.map((s, i) => [s.id, i])),
    rigidGroups: resolveRigidGroups(skeleton),
  };
}

/**
 * A lookup of the document skeleton's segments by their two end points' ids, in either order: the
 * segment's index, or undefined (a valid project joins two points by one segment at most).
 */
export function segmentByEnds(skeleton: DocumentSkeleton): (a: string, b: string) => SegmentId | undefined {
  const key = (a: string, b: string) => JSON.stringify(a < b ? [a, b] : [b, a]);
  const byEnds = new Map(skeleton.segments.map((s, i) => [key(s.a, s.b), i]));
  return (a, b) => byEnds.get(key(a, b));
}

/**
 * The document skeleton's rigid groups in core's indices, robust to skeleton edits made since
 * they were recorded: a segment is found by its two end points (either order) and must touch the
 * group's point; a segment that no longer exists, or is listed twice, is dropped, and so is a
 * group left with fewer than two segments (one segment is no rigid body) or whose point is gone.
 */
export function resolveRigidGroups(skeleton: DocumentSkeleton): RigidGroup[] {
  const jointOf = new Map(skeleton.points.map((p, i) => [p.id, i]));
  const segmentOf = segmentByEnds(skeleton);
  const groups: RigidGroup[] = [];
  for (const g of skeleton.rigidGroups ?? []) {
    const joint = jointOf.get(g.joint);
    if (joint === undefined) continue;
    const found = new Set<SegmentId>();
    for (const [a, b] of g.segments) {
      const s = segmentOf(a, b);
      if (s !== undefined && (a === g.joint || b === g.joint)) found.add(s);
    }
    if (found.size >= 2) groups.push({ joint, segments: [...found] });
  }
  return groups;
}

/**
 * The document form of core rigid groups on a skeleton whose point and segment ids are given by
 * index: each segment as its two end points' ids, the group's point first.
 */
export function rigidGroupsToDocument(skeleton: Skeleton, groups: readonly RigidGroup[], pointIds: readonly string[]): DocumentRigidGroup[] {
  return groups.map((g) => ({
    joint: pointIds[g.joint],
    segments: g.segments.map((s): [string, string] => {
      const { a, b } = skeleton.segments[s];
      return [pointIds[g.joint], pointIds[a === g.joint ? b : a]];
    }),
  }));
}

/**
 * The document form of a core {@link Skeleton} (a template, or one read from BVH, with the rigid
 * groups the capture showed): joint names become point names, and ids are `${prefix}p<index>` /
 * `${prefix}s<index>`.
 */
export function skeletonToDocument(skeleton: Skeleton, prefix = '', rigidGroups: readonly RigidGroup[] = []): DocumentSkeleton {
  const ids = skeleton.joints.map((_, i) => `${prefix}p${i}`);
  return {
    points: skeleton.joints.map((j, i) => ({
      id: ids[i],
      name: j.name,
      rest: [...j.rest],
      lock: j.lock ? { point: [...j.lock.point], normal: [...j.lock.normal] } : null,
    })),
    segments: skeleton.segments.map((s, i) => ({ id: `${prefix}s${i}`, a: ids[s.a], b: ids[s.b] })),
    // Absent rather than empty, so a template's document form is what it was before version 6.
    ...(rigidGroups.length ? { rigidGroups: rigidGroupsToDocument(skeleton, rigidGroups, ids) } : {}),
  };
}

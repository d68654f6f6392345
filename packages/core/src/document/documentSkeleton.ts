import type { JointId, SegmentId, Skeleton } from '../skeleton/skeleton.ts';
import { distance } from '../math/vec3.ts';
import type { DocumentSkeleton } from './schema.ts';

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
}

/**
 * Converts a validated document skeleton into core's {@link Skeleton}: joints in point order,
 * named by point name, with rest positions, plane locks and segment lengths from the rest pose.
 * Throws on an unknown point id — a validated document has none.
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
  };
}

/**
 * The document form of a core {@link Skeleton} (a template, or one read from BVH): joint names
 * become point names, and ids are `${prefix}p<index>` / `${prefix}s<index>` unless given.
 */
export function skeletonToDocument(skeleton: Skeleton, prefix = ''): DocumentSkeleton {
  const ids = skeleton.joints.map((_, i) => `${prefix}p${i}`);
  return {
    points: skeleton.joints.map((j, i) => ({
      id: ids[i],
      name: j.name,
      rest: [...j.rest],
      lock: j.lock ? { point: [...j.lock.point], normal: [...j.lock.normal] } : null,
    })),
    segments: skeleton.segments.map((s, i) => ({ id: `${prefix}s${i}`, a: ids[s.a], b: ids[s.b] })),
  };
}

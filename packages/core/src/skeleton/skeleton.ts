import { distance, type Vec3, type WorldPoint } from '../math/vec3.ts';

/** Index of a joint (point) in {@link Skeleton.joints}. */
export type JointId = number;
/** Index of a segment in {@link Skeleton.segments}. */
export type SegmentId = number;

/** A plane through `point` with (not necessarily unit) normal `normal`: the thesis' plane-lock. */
export interface Plane {
  point: WorldPoint;
  normal: Vec3;
}

/** A named point of the skeleton with its rest (as-built) 3D position. */
export interface Joint {
  name: string;
  rest: WorldPoint;
  /** Confines the joint to this plane in every frame. */
  lock?: Plane;
}

/** A rigid link between two joints; `length` is the rest length, the one hard constraint. */
export interface Segment {
  a: JointId;
  b: JointId;
  length: number;
}

/**
 * A point-and-segment skeleton: a graph, not a hierarchy. Joints may branch, segments may form
 * cycles, and the graph may have several disconnected parts.
 */
export interface Skeleton {
  joints: Joint[];
  segments: Segment[];
}

/** What the solvers need to walk a skeleton quickly; derived once from a {@link Skeleton}. */
export interface SkeletonTopology {
  /** For each joint, the segments touching it. */
  jointSegments: SegmentId[][];
  /** For each joint, the index of its connected part. */
  part: number[];
  /** Number of connected parts. */
  partCount: number;
  /** For each part, its most central joint (smallest eccentricity, lowest id on ties). */
  partCenter: JointId[];
  /** Joint id by name. */
  byName: Map<string, JointId>;
}

/** Input for {@link makeSkeleton}: joints and segments named by joint name. */
export interface SkeletonSpec {
  joints: Joint[];
  segments: [string, string][];
}

/**
 * Builds a skeleton from named joints and segments, taking each segment's length from the rest
 * pose. Throws a specific sentence on duplicate or unknown names or a self-segment — callers at
 * a file boundary validate first.
 */
export function makeSkeleton(spec: SkeletonSpec): Skeleton {
  const byName = new Map<string, JointId>();
  spec.joints.forEach((j, i) => {
    if (byName.has(j.name)) throw new Error(`makeSkeleton: duplicate joint name "${j.name}"`);
    byName.set(j.name, i);
  });
  const segments = spec.segments.map(([an, bn]): Segment => {
    const a = byName.get(an);
    const b = byName.get(bn);
    if (a === undefined) throw new Error(`makeSkeleton: segment names unknown joint "${an}"`);
    if (b === undefined) throw new Error(`makeSkeleton: segment names unknown joint "${bn}"`);
    if (a === b) throw new Error(`makeSkeleton: segment joins "${an}" to itself`);
    return { a, b, length: distance(spec.joints[a].rest, spec.joints[b].rest) };
  });
  return { joints: spec.joints, segments };
}

/** The segment key used in files and flips: `"a>b"` by joint names. */
export function segmentKey(skeleton: Skeleton, s: SegmentId): string {
  const seg = skeleton.segments[s];
  return `${skeleton.joints[seg.a].name}>${skeleton.joints[seg.b].name}`;
}

/** The segment joining joints `a` and `b` (either way round), or -1 if none does. */
export function segmentBetween(skeleton: Skeleton, a: JointId, b: JointId): SegmentId {
  return skeleton.segments.findIndex((s) => (s.a === a && s.b === b) || (s.a === b && s.b === a));
}

/** The joint at the other end of segment `s` from joint `j`. */
export function otherEnd(seg: Segment, j: JointId): JointId {
  return seg.a === j ? seg.b : seg.a;
}

/** Derives adjacency, connected parts and each part's central joint. */
export function skeletonTopology(skeleton: Skeleton): SkeletonTopology {
  const n = skeleton.joints.length;
  const jointSegments: SegmentId[][] = Array.from({ length: n }, () => []);
  skeleton.segments.forEach((seg, s) => {
    jointSegments[seg.a].push(s);
    jointSegments[seg.b].push(s);
  });
  const byName = new Map<string, JointId>();
  skeleton.joints.forEach((j, i) => byName.set(j.name, i));

  const part = new Array<number>(n).fill(-1);
  const members: JointId[][] = [];
  for (let start = 0; start < n; start++) {
    if (part[start] !== -1) continue;
    const id = members.length;
    const list = bfsOrder(skeleton, jointSegments, start);
    for (const j of list) part[j] = id;
    members.push(list);
  }

  // Eccentricity by BFS from every member: O(n * (n + m)), fine for skeletons of hundreds.
  const partCenter = members.map((list) => {
    let best = list[0];
    let bestEcc = Infinity;
    for (const j of list) {
      const ecc = bfsDepths(skeleton, jointSegments, j).max;
      if (ecc < bestEcc) {
        bestEcc = ecc;
        best = j;
      }
    }
    return best;
  });
  return { jointSegments, part, partCount: members.length, partCenter, byName };
}

function bfsOrder(skeleton: Skeleton, jointSegments: SegmentId[][], start: JointId): JointId[] {
  const seen = new Set<JointId>([start]);
  const order = [start];
  for (let i = 0; i < order.length; i++) {
    for (const s of jointSegments[order[i]]) {
      const o = otherEnd(skeleton.segments[s], order[i]);
      if (!seen.has(o)) {
        seen.add(o);
        order.push(o);
      }
    }
  }
  return order;
}

function bfsDepths(skeleton: Skeleton, jointSegments: SegmentId[][], start: JointId): { max: number } {
  const depth = new Map<JointId, number>([[start, 0]]);
  const queue = [start];
  let max = 0;
  for (let i = 0; i < queue.length; i++) {
    const j = queue[i];
    const d = depth.get(j)!;
    for (const s of jointSegments[j]) {
      const o = otherEnd(skeleton.segments[s], j);
      if (!depth.has(o)) {
        depth.set(o, d + 1);
        max = Math.max(max, d + 1);
        queue.push(o);
      }
    }
  }
  return { max };
}

/** Rest positions of every joint, as a fresh pose-positions array. */
export function restPositions(skeleton: Skeleton): WorldPoint[] {
  return skeleton.joints.map((j) => [j.rest[0], j.rest[1], j.rest[2]]);
}

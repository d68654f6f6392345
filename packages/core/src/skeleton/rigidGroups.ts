import { distance, type WorldPoint } from '../math/vec3.ts';
import { otherEnd, skeletonTopology, type JointId, type SegmentId, type Skeleton } from './skeleton.ts';

/**
 * Segments meeting at `joint` whose far ends keep their distances to each other: they move as one
 * rigid body with the joint (a pelvis with both hip points, a hand with its knuckles, a limb and
 * the twist bones a rig hangs beside it). The sequence solve chooses their toward/away states
 * together, as that body or its mirror image, instead of one limb at a time.
 */
export interface RigidGroup {
  joint: JointId;
  segments: SegmentId[];
}

/**
 * The rigid groups of a skeleton, read off example poses of it (a motion capture, keyed poses):
 * two segments at a joint are rigid together when the distance between their far ends never
 * varies by more than `tolerance` of their rest distance; a group is a connected set of such
 * pairs. A pair whose far ends coincide at rest carries no shape and is left out.
 */
export function rigidGroupsFromPoses(skeleton: Skeleton, poses: Iterable<WorldPoint[]>, tolerance = 1e-4): RigidGroup[] {
  const { jointSegments } = skeletonTopology(skeleton);
  const pairs: { joint: JointId; s: SegmentId; t: SegmentId; far: [JointId, JointId]; rest: number; lo: number; hi: number }[] = [];
  jointSegments.forEach((segs, joint) => {
    for (let i = 0; i < segs.length; i++) {
      for (let k = i + 1; k < segs.length; k++) {
        const far: [JointId, JointId] = [otherEnd(skeleton.segments[segs[i]], joint), otherEnd(skeleton.segments[segs[k]], joint)];
        const rest = distance(skeleton.joints[far[0]].rest, skeleton.joints[far[1]].rest);
        if (rest > 0) pairs.push({ joint, s: segs[i], t: segs[k], far, rest, lo: rest, hi: rest });
      }
    }
  });
  for (const pts of poses) {
    for (const pair of pairs) {
      const d = distance(pts[pair.far[0]], pts[pair.far[1]]);
      if (d < pair.lo) pair.lo = d;
      if (d > pair.hi) pair.hi = d;
    }
  }
  const groups: RigidGroup[] = [];
  jointSegments.forEach((segs, joint) => {
    const rigid = pairs.filter((p) => p.joint === joint && p.hi - p.lo <= tolerance * p.rest);
    // Connected components of the rigid pairs among this joint's segments.
    const group = new Map<SegmentId, number>(segs.map((s, i) => [s, i]));
    const find = (s: SegmentId): number => {
      let g = group.get(s)!;
      while (group.get(segs[g])! !== g) g = group.get(segs[g])!;
      return g;
    };
    for (const p of rigid) group.set(segs[find(p.s)], find(p.t));
    const members = new Map<number, SegmentId[]>();
    for (const s of segs) if (rigid.some((p) => p.s === s || p.t === s)) members.set(find(s), [...(members.get(find(s)) ?? []), s]);
    for (const m of members.values()) if (m.length > 1) groups.push({ joint, segments: m });
  });
  return groups;
}

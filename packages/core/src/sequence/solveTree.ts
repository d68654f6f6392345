import { cross, length, sub, type WorldPoint } from '../math/vec3.ts';
import type { RigidGroup } from '../skeleton/rigidGroups.ts';
import { otherEnd, type JointId, type SegmentId, type Skeleton } from '../skeleton/skeleton.ts';
import { spanningTree, type SpanningTree } from '../skeleton/spanningTree.ts';
import type { FrameInput, SolveProblem } from '../solve/problem.ts';
import { MAX_RIGID_TRACKS } from './chooseSigns.ts';

/**
 * The spanning tree the solve walks: per part, rooted at a joint pinned in every frame (else a
 * plane-locked joint, else the part's central joint). Segments left out close cycles. A joint
 * pinned in some frames only is no root: a free root's depth is read off the figure's drawn size
 * and its farthest fit (see freeRoot.ts), which say where the figure is, not where a swinging
 * ankle is (an exact biped, its left ankle pinned every third frame and so the root: 13 px and
 * 0.25 m off); its pins are met where they are given (see pinnedSides.ts).
 */
export function solveTree(problem: SolveProblem, frames: FrameInput[]) {
  const { skeleton, topology } = problem;
  const n = skeleton.joints.length;
  const pinCount = new Array<number>(n).fill(0);
  for (const f of frames) f.pins?.forEach((p, j) => p && pinCount[j]++);
  const partRoots: JointId[] = topology.partCenter.map((center, part) => {
    let best = center;
    let bestScore = 0;
    for (let j = 0; j < n; j++) {
      const score = topology.part[j] === part ? (pinCount[j] === frames.length ? 2 : 0) + (skeleton.joints[j].lock ? 1 : 0) : 0;
      if (score > bestScore) {
        best = j;
        bestScore = score;
      }
    }
    return best;
  });
  const tree = spanningTree(skeleton, undefined, partRoots);
  const rootSet = new Set(tree.roots);
  const hasCycle = tree.brokenSegmentIds.length > 0;
  const hasLock = skeleton.joints.some((j, i) => j.lock && !rootSet.has(i));
  return {
    tree,
    /** A frame whose constraints the tree walk alone does not meet. */
    needsRefine(frame: FrameInput): boolean {
      if (hasCycle || hasLock) return true;
      return !!frame.pins?.some((p, j) => p && !rootSet.has(j));
    },
  };
}

/** Children of one joint that move as one rigid body, and the placed joints they keep distances to. */
export interface RigidUnit {
  members: JointId[];
  anchors: JointId[];
}

/**
 * The rigid groups as the tree walk meets them, by child joint: a group's segments that lead to
 * children of its joint are chosen together (in chunks of {@link MAX_RIGID_TRACKS}), its segment
 * from the joint's parent anchors them. A lone child without an anchor is an ordinary limb.
 */
export function rigidUnits(tree: SpanningTree, skeleton: Skeleton, groups: RigidGroup[]): Map<JointId, RigidUnit> {
  const units = new Map<JointId, RigidUnit>();
  for (const { joint, segments } of groups) {
    const members: JointId[] = [];
    const anchors: JointId[] = [];
    for (const s of segments) {
      const far = otherEnd(skeleton.segments[s], joint);
      if (tree.parent[far] === joint && tree.parentSegment[far] === s) members.push(far);
      else if (tree.parentSegment[joint] === s) anchors.push(far);
    }
    if (members.length < 2 && !(members.length === 1 && anchors.length)) continue;
    for (let i = 0; i < members.length; i += MAX_RIGID_TRACKS) {
      const unit = { members: members.slice(i, i + MAX_RIGID_TRACKS), anchors };
      for (const m of unit.members) units.set(m, unit);
    }
  }
  return units;
}

/**
 * Joints at or below the child end of each of `segments` in the tree, as flags by joint id; a
 * child chosen together with others (a rigid unit) brings theirs along.
 */
export function subtreesBelow(tree: SpanningTree, skeleton: Skeleton, segments: SegmentId[], units: Map<JointId, RigidUnit>): Uint8Array {
  const from: JointId[] = [];
  for (const s of segments) {
    const { a, b } = skeleton.segments[s];
    const child = tree.parent[b] === a ? b : a;
    from.push(...(units.get(child)?.members ?? [child]));
  }
  return flagSubtrees(tree, from, new Uint8Array(skeleton.joints.length));
}

/** `flag` (by joint) with every joint at or below each of `from` in the tree set. */
export function flagSubtrees(tree: SpanningTree, from: JointId[], flag: Uint8Array): Uint8Array {
  const stack = [...from];
  while (stack.length) {
    const j = stack.pop()!;
    if (flag[j]) continue;
    flag[j] = 1;
    stack.push(...tree.children[j]);
  }
  return flag;
}

/**
 * For the limb from `p` to `c` where `p` is a point of a rigid body (a unit's member) and the limb
 * with all it carries is shorter than the body's own segment to `p` — a finger bone hanging off a
 * hand's knuckle: the body's joint and a second point of it, out of line with the joint and `p` at
 * rest, so that with `p` they span the body's frame. Null for any other limb.
 */
export function appendageFrame(tree: SpanningTree, skeleton: Skeleton, units: Map<JointId, RigidUnit>, rest: WorldPoint[], p: JointId, c: JointId): [JointId, JointId] | null {
  const unit = units.get(p);
  const g = tree.parent[p];
  if (!unit || g < 0) return null;
  const reach = (j: JointId): number => tree.children[j].reduce((sum, k) => sum + skeleton.segments[tree.parentSegment[k]].length + reach(k), 0);
  if (skeleton.segments[tree.parentSegment[c]].length + reach(c) >= skeleton.segments[tree.parentSegment[p]].length) return null;
  const along = sub(rest[p], rest[g]);
  // Out of line: at least 0.3 of the largest cross product two such offsets can have.
  const second = unit.members.find((m) => {
    const other = sub(rest[m], rest[g]);
    return m !== p && length(cross(along, other)) > 0.3 * length(along) * length(other);
  });
  return second === undefined ? null : [g, second];
}

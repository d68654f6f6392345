import { sub, type WorldPoint } from '../math/vec3.ts';
import type { JointId, Skeleton } from '../skeleton/skeleton.ts';
import type { SpanningTree } from '../skeleton/spanningTree.ts';
import { MAX_MARGIN } from './viterbiSigns.ts';
import type { SegmentTrack } from './segmentTrack.ts';
import { flagSubtrees, type RigidUnit } from './solveTree.ts';

/**
 * How far off its sibling's line, as a share of its own length, a limb's far end may lie at rest
 * and still follow it. The shared rigs' twist bones lie 0.03–1.5% off their bone's line (too far
 * for a rigid group, and they turn about it), a toe's "share bone" on the toe.
 */
const FOLLOW_TOLERANCE = 0.05;

/**
 * Limbs that lie along a longer limb from the same joint — a twist bone halfway along its bone, a
 * rig's duplicate of a bone — by child joint, with the child of the limb each follows (the longest
 * such sibling; of equal ones, the first). Such a limb says nothing of its own about which side of
 * the picture plane its bone is on, and, short and near its bone's line, its own depth's sign is
 * read off less than the bone's: it takes the side that keeps it on the bone. Members of rigid
 * units are chosen with their unit instead.
 */
export function boneFollowers(tree: SpanningTree, skeleton: Skeleton, units: Map<JointId, RigidUnit>, rest: WorldPoint[]): Map<JointId, JointId> {
  const followers = new Map<JointId, JointId>();
  const lengthTo = (c: JointId) => skeleton.segments[tree.parentSegment[c]].length;
  tree.children.forEach((children, p) => {
    for (const c of children) {
      if (units.has(c)) continue;
      const own = lengthTo(c);
      let leader = -1;
      for (const k of children) {
        const len = lengthTo(k);
        if (k === c || len < own || (len === own && k > c)) continue;
        if (leader >= 0 && (len < lengthTo(leader) || (len === lengthTo(leader) && k > leader))) continue;
        const axis = sub(rest[k], rest[p]);
        const offset = sub(rest[c], rest[p]);
        const along = (axis[0] * offset[0] + axis[1] * offset[1] + axis[2] * offset[2]) / len;
        const off = Math.sqrt(Math.max(0, own * own - along * along));
        if (along > 0 && along <= len * (1 + FOLLOW_TOLERANCE) && off <= FOLLOW_TOLERANCE * own) leader = k;
      }
      if (leader >= 0) followers.set(c, leader);
    }
  });
  return followers;
}

/** The walk's order with every follower moved to just after its leader (placed after its own leader if it follows one too). */
export function followerOrder(order: JointId[], followers: Map<JointId, JointId>): JointId[] {
  const out: JointId[] = [];
  const placed = new Set<JointId>();
  const trailing = new Map<JointId, JointId[]>();
  for (const [c, leader] of followers) trailing.set(leader, [...(trailing.get(leader) ?? []), c]);
  const put = (j: JointId) => {
    if (placed.has(j)) return;
    placed.add(j);
    out.push(j);
    for (const c of trailing.get(j) ?? []) put(c);
  };
  // Leaders are siblings and a longer one leads, so every chain of followers starts at a limb
  // that follows none.
  for (const j of order) if (!followers.has(j)) put(j);
  return out;
}

/** `affected` (flags by joint) with the subtree of every follower whose leader it flags: a re-solved bone takes its followers along. */
export function withFollowers(tree: SpanningTree, affected: Uint8Array, followers: Map<JointId, JointId>): Uint8Array {
  return flagSubtrees(tree, [...followers].flatMap(([c, leader]) => (affected[leader] ? [c] : [])), affected);
}

/**
 * A follower's depth sign in every frame, in `chooseSigns`' shape (one track): the one that
 * puts its child nearer its bone — the half-line from its parent through its leader's child as
 * placed — (the animator's fixed signs kept), and the margin of that choice in units of {@link
 * FOLLOW_TOLERANCE} of its length.
 */
export function followSigns(track: SegmentTrack, leader: JointId, positions: WorldPoint[][]): { signs: Int8Array[]; margins: Float64Array[] } {
  const T = track.h.length;
  const signs = new Int8Array(T).fill(1);
  const margins = new Float64Array(T);
  const { e, d, parent } = track;
  const scale = (FOLLOW_TOLERANCE * track.length) ** 2;
  for (let t = 0; t < T; t++) {
    if (!track.drawn[t]) continue;
    const P = positions[t][parent];
    const axis = sub(positions[t][leader], P);
    const len = Math.hypot(axis[0], axis[1], axis[2]);
    // Squared distance of the child's offset from the parent, at depth sign `sign`, to the bone:
    // the half-line from the parent through the leader's child, since a bone pointing along the
    // viewing ray has its mirror image on the same line, behind the parent.
    const offLine = (sign: number) => {
      let sq = 0;
      let along = 0;
      for (let i = 0; i < 3; i++) {
        const v = track.h[t] * e[3 * t + i] + sign * track.half[t] * d[3 * t + i];
        sq += v * v;
        along += len > 0 ? (v * axis[i]) / len : 0;
      }
      return along > 0 ? Math.max(0, sq - along * along) : sq;
    };
    const plus = offLine(1);
    const minus = offLine(-1);
    signs[t] = track.allowed[t] || (minus < plus ? -1 : 1);
    margins[t] = track.allowed[t] ? MAX_MARGIN : Math.min(Math.abs(plus - minus) / scale, MAX_MARGIN);
  }
  return { signs: [signs], margins: [margins] };
}

import { direction, dot, type WorldPoint } from '../math/vec3.ts';
import { otherEnd, type JointId, type SegmentId, type Skeleton } from './skeleton.ts';

/** Turn limits for {@link strokeChains}, in degrees between one segment's direction and the next. */
export interface StrokeChainOptions {
  /** A line goes on through a joint with two segments if it turns by at most this much. */
  bend: number;
  /** A line goes straight through a branching joint only for a pair turning by at most this much. */
  straight: number;
}

/** Defaults for {@link StrokeChainOptions}. */
export const STROKE_CHAIN_DEFAULTS: StrokeChainOptions = { bend: 60, straight: 45 };

/**
 * How someone draws a skeleton as a stick figure: the fewest natural pen lines, each a chain of
 * joints along segments. A line runs on through a two-segment joint unless it turns sharply
 * there (a hip into a thigh), and through a branching joint only along its straightest pair of
 * segments (shoulder to chest to shoulder). Decided once on `pose` (default the rest pose), so
 * the same lines appear in every frame. Every segment is in exactly one line; a closed loop comes
 * back to its first joint; a joint without segments is a line of one joint.
 *
 * @example
 * strokeChains(bipedTemplate()) // pelvis, spine to head, shoulders, arms, thighs to ankles, feet
 */
export function strokeChains(skeleton: Skeleton, pose: readonly WorldPoint[] = skeleton.joints.map((j) => j.rest), options: Partial<StrokeChainOptions> = {}): JointId[][] {
  const o = { ...STROKE_CHAIN_DEFAULTS, ...options };
  const segs = skeleton.segments;
  const at: SegmentId[][] = skeleton.joints.map(() => []);
  segs.forEach((s, i) => {
    at[s.a].push(i);
    at[s.b].push(i);
  });
  // link.get(`${joint} ${segment}`) = the segment the line continues along through that joint.
  const link = new Map<string, SegmentId>();
  const cosine = (deg: number) => Math.cos((deg * Math.PI) / 180);
  /** Cosine of the turn from coming in along s1 into j to leaving along s2. */
  const turn = (j: JointId, s1: SegmentId, s2: SegmentId) =>
    dot(direction(pose[otherEnd(segs[s1], j)], pose[j]), direction(pose[j], pose[otherEnd(segs[s2], j)]));
  at.forEach((list, j) => {
    const limit = cosine(list.length === 2 ? o.bend : o.straight);
    const pairs: [number, SegmentId, SegmentId][] = [];
    for (let x = 0; x < list.length; x++) {
      for (let y = x + 1; y < list.length; y++) {
        const c = turn(j, list[x], list[y]);
        if (c >= limit) pairs.push([c, list[x], list[y]]);
      }
    }
    // Straightest first; each segment continues into at most one other at this joint.
    pairs.sort((p, q) => q[0] - p[0] || p[1] - q[1] || p[2] - q[2]);
    for (const [, s1, s2] of pairs) {
      if (link.has(`${j} ${s1}`) || link.has(`${j} ${s2}`)) continue;
      link.set(`${j} ${s1}`, s2);
      link.set(`${j} ${s2}`, s1);
    }
  });

  const used = new Set<SegmentId>();
  const chains: JointId[][] = [];
  /** Walks from `start` along `s` and its links until the line ends or closes. */
  const walk = (start: JointId, s: SegmentId): JointId[] => {
    const chain = [start];
    let j = start;
    let seg: SegmentId | undefined = s;
    while (seg !== undefined && !used.has(seg)) {
      used.add(seg);
      j = otherEnd(segs[seg], j);
      chain.push(j);
      seg = link.get(`${j} ${seg}`);
    }
    return chain;
  };
  // Open lines start at a joint where a segment has no continuation; what is left are loops.
  segs.forEach((s, i) => {
    for (const end of [s.a, s.b]) if (!used.has(i) && !link.has(`${end} ${i}`)) chains.push(walk(end, i));
  });
  segs.forEach((s, i) => {
    if (!used.has(i)) chains.push(walk(s.a, i));
  });
  at.forEach((list, j) => list.length === 0 && chains.push([j]));
  return chains;
}

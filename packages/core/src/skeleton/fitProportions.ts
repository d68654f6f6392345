import { selectKth } from '../math/selectKth.ts';
import type { PixelPoint, WorldPoint } from '../math/vec3.ts';
import { makeSkeleton, segmentBetween, skeletonTopology, type JointId, type Skeleton } from './skeleton.ts';
import { spanningTree } from './spanningTree.ts';

/** A skeleton refitted to a drawing's proportions, and each segment's new length over its old. */
export interface ProportionFit {
  skeleton: Skeleton;
  factors: number[];
}

/** Fewest frames with a segment drawn for its length to be read; below it the segment keeps the overall scale. */
const MIN_FRAMES = 10;
/** The share of a frame's limbs (drawn size over fitted length) below the one read as the frame's scale. */
const FRAME_QUANTILE = 0.8;
/** The share of a segment's frames (drawn length over the frame's scale) below the one read as its length. */
const LENGTH_QUANTILE = 0.9;
/** Rounds of the alternation between frame scales and lengths. */
const ROUNDS = 5;
/** Most a segment's factor may differ from the median factor (a ratio either way): beyond it, the drawing is wrong, not the template. */
const MAX_FACTOR = 2;

/**
 * `skeleton`'s segment lengths fitted to a drawn sequence (`targets[t][joint]`, pixels, undefined
 * where not drawn), its overall size kept (the sum of its lengths): for footage of someone whose
 * proportions are not the template's. A limb is drawn at most its length times the frame's scale
 * (shorter where it is foreshortened), so each frame's scale and each limb's length are read as
 * upper envelopes, in turn: the frame's scale as a high quantile of its limbs' drawn lengths over
 * their lengths, each limb's length as a high quantile over frames of its drawn length over the
 * frame's scale. A left and a right limb (`left…` and `right…` names) get their mean. Each new
 * segment keeps its rest direction, the tree walked from the part's centre, and the skeleton is
 * moved so its lowest point stays where it was (a template standing on the floor still does).
 * Null where the sequence is too short to say (fewer than {@link MIN_FRAMES} frames).
 */
export function fitProportions(skeleton: Skeleton, targets: readonly (readonly (PixelPoint | undefined)[])[]): ProportionFit | null {
  const T = targets.length;
  const S = skeleton.segments.length;
  if (T < MIN_FRAMES || S === 0) return null;
  // drawn[s * T + t]: segment s's drawn length in frame t, NaN where either end is not drawn.
  const drawn = new Float64Array(S * T).fill(NaN);
  skeleton.segments.forEach((seg, s) => {
    for (let t = 0; t < T; t++) {
      const a = targets[t][seg.a], b = targets[t][seg.b];
      if (a && b) drawn[s * T + t] = Math.hypot(b[0] - a[0], b[1] - a[1]);
    }
  });
  const lengths = skeleton.segments.map((seg) => seg.length);
  const scale = new Float64Array(T).fill(NaN);
  const pool = new Float64Array(Math.max(S, T));
  const mirror = mirrorSegments(skeleton);
  for (let round = 0; round < ROUNDS; round++) {
    for (let t = 0; t < T; t++) {
      let n = 0;
      for (let s = 0; s < S; s++) if (drawn[s * T + t] > 0 && lengths[s] > 0) pool[n++] = drawn[s * T + t] / lengths[s];
      scale[t] = n >= 3 ? selectKth(pool.subarray(0, n), Math.floor(FRAME_QUANTILE * (n - 1))) : NaN;
    }
    const read = skeleton.segments.map((_, s) => {
      let n = 0;
      for (let t = 0; t < T; t++) if (drawn[s * T + t] > 0 && scale[t] > 0) pool[n++] = drawn[s * T + t] / scale[t];
      return n >= MIN_FRAMES ? selectKth(pool.subarray(0, n), Math.floor(LENGTH_QUANTILE * (n - 1))) : NaN;
    });
    // Each segment's factor against the original, a pair's shared, the unread ones at the median's.
    const factor = read.map((L, s) => L / skeleton.segments[s].length);
    const paired = factor.map((f, s) => (mirror[s] >= 0 && Number.isFinite(factor[mirror[s]]) ? (Number.isFinite(f) ? (f + factor[mirror[s]]) / 2 : factor[mirror[s]]) : f));
    const known = Float64Array.from(paired.filter((f) => Number.isFinite(f)));
    if (!known.length) return null;
    const typical = selectKth(known, known.length >> 1);
    paired.forEach((f, s) => (lengths[s] = skeleton.segments[s].length * (Number.isFinite(f) ? f : typical)));
  }
  // Each factor within MAX_FACTOR of their median, then all scaled so the overall size is the template's.
  const raw = lengths.map((L, s) => L / skeleton.segments[s].length);
  const median = selectKth(Float64Array.from(raw), raw.length >> 1);
  const bounded = raw.map((f) => Math.min(median * MAX_FACTOR, Math.max(median / MAX_FACTOR, f)));
  const total = skeleton.segments.reduce((sum, seg) => sum + seg.length, 0);
  const fitted = skeleton.segments.reduce((sum, seg, s) => sum + seg.length * bounded[s], 0);
  const factors = bounded.map((f) => (f * total) / fitted);
  return { skeleton: withLengths(skeleton, factors), factors };
}

/** For each segment, the one that mirrors it (its ends' names with `left` and `right` swapped), or -1. */
function mirrorSegments(skeleton: Skeleton): number[] {
  const { byName } = skeletonTopology(skeleton);
  const mirrorOf = (j: JointId) => {
    const name = skeleton.joints[j].name;
    return byName.get(name.startsWith('left') ? `right${name.slice(4)}` : name.startsWith('right') ? `left${name.slice(5)}` : name);
  };
  return skeleton.segments.map((seg, s) => {
    const a = mirrorOf(seg.a), b = mirrorOf(seg.b);
    const m = a === undefined || b === undefined ? -1 : segmentBetween(skeleton, a, b);
    return m === s ? -1 : m;
  });
}

/** `skeleton` with each tree segment scaled by its factor along its rest direction, its lowest point kept. */
function withLengths(skeleton: Skeleton, factors: number[]): Skeleton {
  const tree = spanningTree(skeleton);
  const rest = skeleton.joints.map((j) => j.rest);
  const placed: WorldPoint[] = rest.map((p) => [p[0], p[1], p[2]]);
  for (const j of tree.order) {
    const p = tree.parent[j];
    if (p < 0) continue;
    const f = factors[tree.parentSegment[j]];
    placed[j] = [placed[p][0] + (rest[j][0] - rest[p][0]) * f, placed[p][1] + (rest[j][1] - rest[p][1]) * f, placed[p][2] + (rest[j][2] - rest[p][2]) * f];
  }
  const drop = Math.min(...rest.map((p) => p[1])) - Math.min(...placed.map((p) => p[1]));
  return makeSkeleton({
    joints: skeleton.joints.map((j, i) => ({ ...j, rest: [placed[i][0], placed[i][1] + drop, placed[i][2]] })),
    segments: skeleton.segments.map((seg) => [skeleton.joints[seg.a].name, skeleton.joints[seg.b].name]),
  });
}

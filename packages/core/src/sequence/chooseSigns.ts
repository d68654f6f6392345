import { addScaled, distance, dot, normalize, scale, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import type { JointId, SegmentId } from '../skeleton/skeleton.ts';
import type { SolveProblem } from '../solve/problem.ts';
import { priorCost, type PosePrior } from './posePriors.ts';
import { viterbiSigns } from './viterbiSigns.ts';

/** One segment over the whole sequence, measured and denoised, waiting for its depth signs. */
export interface SegmentTrack {
  segment: SegmentId;
  parent: JointId;
  child: JointId;
  length: number;
  /** In-picture length per frame: distance from the placed parent to the child's drawn ray. */
  h: Float64Array;
  /** Depth magnitude per frame, sqrt(L² - h²); 0 where drawn too long. */
  half: Float64Array;
  drawn: Uint8Array;
  /** Unit in-picture direction from the parent towards the ray. */
  e: Vec3[];
  /** Unit viewing direction at the child: depth is measured along it. */
  d: Vec3[];
  /** The sign the animator's flip fixes in each frame (+1 / -1), 0 where free. */
  allowed: Int8Array;
  /** The depth change between frames (third difference) that costs one unit of smoothness. */
  accScale: number;
  /** Drawing noise left in `h` after smoothing, scene units (0 for an exact drawing). */
  residual: number;
  /** Plausibility priors on this segment whose joints are placed. */
  priors: PosePrior[];
}

/** What {@link chooseSigns} reads besides the tracks. */
export interface SignContext {
  /** The rest pose: frame 0 leans to its side, and rigid distances are read off it. */
  rest: WorldPoint[];
  /** Every frame's joints as placed so far (the tracks' parents are). */
  positions: WorldPoint[][];
  /**
   * Whether the tracks move as one rigid body (they leave one joint), and the placed joints that
   * body keeps its distances to (the far end of the segment leading into the joint).
   */
  rigid: { anchors: JointId[] } | null;
}

/** Most limbs a rigid body's joint choice enumerates (2^n combinations per frame). */
export const MAX_RIGID_TRACKS = 8;

/**
 * The depth sign of each track in every frame, by {@link viterbiSigns}. A lone limb has two
 * candidates per frame, ±depth. Limbs that move as one rigid body (a hand's knuckles, a pelvis,
 * a bone with a twist bone beside it) are chosen together: per frame the sign combination that
 * best keeps their rest distances, and the best one with the deepest limb mirrored — the body
 * and its mirror image — scored on the smoothness of all their depths at once, so a body is never
 * torn apart limb by limb. Frames that say nothing about depth (a limb undrawn, or every limb
 * drawn longer than it is) stay out of the choice and are bridged by divided differences; they
 * keep the nearest frame's signs. The first informative frame inherits from the rest pose, as in
 * the thesis; priors add their costs per frame and candidate.
 */
export function chooseSigns(problem: SolveProblem, tracks: SegmentTrack[], ctx: SignContext): { signs: Int8Array[]; margin: Float64Array } {
  const n = tracks.length;
  if (n > MAX_RIGID_TRACKS) throw new Error(`chooseSigns: ${n} tracks, at most ${MAX_RIGID_TRACKS} are chosen together`);
  const T = tracks[0].h.length;
  const informative: number[] = [];
  for (let t = 0; t < T; t++) {
    if (tracks.every((k) => k.drawn[t]) && tracks.some((k) => k.h[t] <= k.length * (1 + 1e-9))) informative.push(t);
  }
  const K = informative.length;
  const pairs = ctx.rigid ? rigidPairs(tracks, ctx.rigid.anchors, ctx.rest) : [];
  const candidates = new Float64Array(2 * K * n);
  const chosenCombo = new Int32Array(2 * K);
  const allowedK = new Int8Array(K);
  const unary = new Float64Array(2 * K);
  const child: WorldPoint[][] = tracks.map(() => [
    [0, 0, 0],
    [0, 0, 0],
  ]);
  const comboCost = new Float64Array(1 << n);
  informative.forEach((t, k) => {
    tracks.forEach((track, j) => {
      const P = ctx.positions[t][track.parent];
      for (const [bit, sign] of [[0, 1], [1, -1]] as const) {
        for (let i = 0; i < 3; i++) child[j][bit][i] = P[i] + track.h[t] * track.e[t][i] + sign * track.half[t] * track.d[t][i];
      }
    });
    // Every sign combination the animator's flips allow, scored by the rigid distances it breaks.
    let pivot = 0;
    tracks.forEach((track, j) => track.half[t] > tracks[pivot].half[t] && (pivot = j));
    let best = -1;
    for (let combo = 0; combo < 1 << n; combo++) {
      comboCost[combo] = Infinity;
      if (tracks.some((track, j) => track.allowed[t] !== 0 && track.allowed[t] !== ((combo >> j) & 1 ? -1 : 1))) continue;
      let cost = 0;
      for (const pair of pairs) {
        const a = child[pair.i][(combo >> pair.i) & 1];
        const b = pair.j < 0 ? ctx.positions[t][pair.anchor] : child[pair.j][(combo >> pair.j) & 1];
        cost += ((distance(a, b) - pair.rest) / pair.sigma) ** 2;
      }
      comboCost[combo] = cost;
      if (best < 0 || cost < comboCost[best]) best = combo;
    }
    let mirror = -1;
    for (let combo = 0; combo < 1 << n; combo++) {
      if (((combo ^ best) >> pivot) & 1 && comboCost[combo] < (mirror < 0 ? Infinity : comboCost[mirror])) mirror = combo;
    }
    if (mirror < 0) allowedK[k] = 1;
    [best, mirror < 0 ? best : mirror].forEach((combo, bit) => {
      chosenCombo[2 * k + bit] = combo;
      unary[2 * k + bit] = comboCost[combo];
      tracks.forEach((track, j) => {
        const sign = (combo >> j) & 1 ? -1 : 1;
        candidates[(2 * k + bit) * n + j] = (sign * track.half[t]) / track.accScale;
        const dir = normalize(addScaled(scale(track.e[t], track.h[t]), track.d[t], sign * track.half[t]));
        for (const prior of track.priors) unary[2 * k + bit] += priorCost(problem.skeleton, prior, track.parent, ctx.positions[t], dir);
        if (k === 0) {
          const restDepth = dot(sub(ctx.rest[track.child], ctx.rest[track.parent]), track.d[t]);
          unary[2 * k + bit] += ((sign * track.half[t] - restDepth) / (0.5 * track.length)) ** 2;
        }
      });
    });
  });
  const chosen = viterbiSigns(candidates, n, allowedK, unary, informative);
  const signs = tracks.map(() => new Int8Array(T));
  const margin = new Float64Array(T);
  informative.forEach((t, k) => {
    const combo = chosenCombo[2 * k + (chosen.signs[k] > 0 ? 0 : 1)];
    tracks.forEach((_, j) => (signs[j][t] = (combo >> j) & 1 ? -1 : 1));
    margin[t] = chosen.margin[k];
  });
  // Frames left out keep the signs of the informative frame before them (after, at the start).
  let from = informative.length ? informative[0] : -1;
  for (let t = 0; t < T; t++) {
    if (signs[0][t] !== 0) from = t;
    else tracks.forEach((_, j) => (signs[j][t] = from >= 0 ? signs[j][from] : 1));
  }
  return { signs, margin };
}

/** A distance a rigid body keeps: between two tracks' children, or a child and an anchor (j = -1). */
interface RigidPair {
  i: number;
  j: number;
  anchor: JointId;
  rest: number;
  /** Distance error that costs one unit: the drawing noise both ends carry, at least 1% of `rest`. */
  sigma: number;
}

function rigidPairs(tracks: SegmentTrack[], anchors: JointId[], rest: WorldPoint[]): RigidPair[] {
  const pairs: RigidPair[] = [];
  const sigma = (r: number, a: number, b: number) => Math.hypot(3 * a, 3 * b, 0.01 * r);
  tracks.forEach((ti, i) => {
    tracks.forEach((tj, j) => {
      if (j <= i) return;
      const r = distance(rest[ti.child], rest[tj.child]);
      pairs.push({ i, j, anchor: -1, rest: r, sigma: sigma(r, ti.residual, tj.residual) });
    });
    for (const anchor of anchors) {
      const r = distance(rest[ti.child], rest[anchor]);
      pairs.push({ i, j: -1, anchor, rest: r, sigma: sigma(r, ti.residual, 0) });
    }
  });
  return pairs.filter((p) => p.rest > 0);
}

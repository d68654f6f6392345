import { pixelRay, type Ray } from '../camera/camera.ts';
import { addScaled, cross, direction, distance, dot, normalize, scale, sub, type PixelPoint, type Vec3, type WorldPoint } from '../math/vec3.ts';
import type { Flip } from '../skeleton/pose.ts';
import type { JointId, Skeleton } from '../skeleton/skeleton.ts';
import type { SpanningTree } from '../skeleton/spanningTree.ts';
import { convertLine } from '../solve/convertLine.ts';
import type { SolveProblem } from '../solve/problem.ts';
import { priorCost, type PosePrior } from './posePriors.ts';
import { limbRay, vecAt, type SegmentTrack } from './segmentTrack.ts';
import { viterbiSigns } from './viterbiSigns.ts';

/** What {@link chooseSigns} reads besides the tracks. */
export interface SignContext {
  /** The rest pose: frame 0 leans to its side, and rigid distances are read off it. */
  rest: WorldPoint[];
  /** Every frame's joints as placed so far (the tracks' parents are). */
  positions: WorldPoint[][];
  /**
   * Whether the tracks move as one rigid body (they leave one joint), the placed joints that
   * body keeps its distances to (the far end of the segment leading into the joint), and whether
   * that joint is the root of the walk (see {@link chooseSigns} for what that changes).
   */
  rigid: { anchors: JointId[]; atRoot: boolean } | null;
  /**
   * Per track, the limbs its child carries ({@link carriedLimbs}). On an exact drawing under a
   * perspective camera the two depths of a joint are not mirror images for what hangs below it:
   * the wrong one can leave a limb it carries, or one further down, drawn longer than it can
   * reach, which the true pose never does.
   */
  carried: CarriedLimb[][] | null;
  /** The drawing's targets by frame and joint. */
  targets: (PixelPoint | undefined)[][];
  /**
   * When each frame comes, in frames at the solve's rate (0, 1, 2, ... for evenly spaced ones): a
   * drawing held longer than the others leaves a longer time to the next, which the sign choice's
   * differences span (see {@link viterbiSigns}).
   */
  times: Float64Array;
}

/** A limb below a track's child, with those it carries in turn ({@link carriedLimbs}). */
export interface CarriedLimb {
  /** Its far end. */
  joint: JointId;
  length: number;
  carried: CarriedLimb[];
}

/**
 * Drawing noise left after smoothing, as a share of a limb's length, up to which a drawing counts
 * as near exact: every rigid body is used (beyond it only those of several limbs away from the
 * root: see {@link chooseSigns}), appendages are also kept smooth in their body's frame, and the
 * priors for rough drawings (`rough`, see {@link PosePrior}) are left out.
 */
const NEAR_EXACT_NOISE = 0.01;

/**
 * A carried limb drawn longer than it is by this share of its length from a candidate costs
 * {@link CARRIED_WEIGHT} (less in proportion below it): exact drawings meet lengths to rounding.
 */
const CARRIED_SLACK = 0.005;
/** A quarter of a plausibility prior broken completely (accuracy bench, exact drawings: 1 of 0.25-4 best). */
const CARRIED_WEIGHT = 1;
/**
 * How many levels of carried limbs are checked: exact drawings' median 2.1 mm with one, 2.0 with
 * two, 1.9 with three (12 runs better by over 1 mm, 3 worse).
 */
const CARRIED_DEPTH = 3;

/** The limbs below `joint` in the tree, {@link CARRIED_DEPTH} levels deep. */
export function carriedLimbs(tree: SpanningTree, skeleton: Skeleton, joint: JointId, depth = CARRIED_DEPTH): CarriedLimb[] {
  if (depth === 0) return [];
  return tree.children[joint].map((c) => ({ joint: c, length: skeleton.segments[tree.parentSegment[c]].length, carried: carriedLimbs(tree, skeleton, c, depth - 1) }));
}

/**
 * The weight of the hinges below a track ({@link hingesBelowCost}) against its own priors. Accuracy
 * bench, all 116 runs, medians: exact drawings 0.9 → 0.7 mm, 5% 73.6 → 69.5, 10% 90.7 → 84.8, the
 * hand model 93.3 → 92.0. Other weights, 5% drawings on every third clip (mean 74.8 mm without):
 * 0.1 70.7, 0.3 69.4 (16 runs better by over 1 mm, 5 worse), 1 70.2 (10 worse), 3 70.0 (12 worse).
 */
const HINGE_LOOKAHEAD_WEIGHT = 0.3;

/**
 * The weight of an appendage's smoothness in its body's frame against its depth's ({@link
 * inBodyFrame}). Accuracy bench, exact drawings, every third clip: presses 248 → 196 at 0.3, 198
 * at 1, 217 at 3, 289 at 10, every run's error unchanged.
 */
const BODY_FRAME_WEIGHT = 0.5;

/**
 * Fewest limbs a rigid body away from the root needs to be chosen as one on a rough drawing. Two
 * limbs (a chest with both shoulders, a bone with its twist bone, a toe with a rig's copy of it)
 * keep only their distance, which a rough drawing's proportions bend as much as it tells ++ from
 * +−; three or more also keep a handedness. Accuracy bench, all 116 runs, 3 against 2: mean
 * 71.3 → 69.8 mm at 5% (21 runs better by over 1 mm, 13 worse), 86.9 → 86.3 at 10% (19 / 11), the
 * hand model 93.1 → 90.6 (28 / 12, median 87.0 → 86.1); at 12 drawings a second about even (5%
 * mean 80.2 → 80.0, 20 / 21, median 72.7 → 73.6; 10% mean 97.6 → 96.6, 16 / 13). The shared clips
 * as the 19-point biped with a pelvis and a chest of two limbs each, hand model: with 2 the median
 * went 87.0 → 92.5 mm against no bodies at all, with 3 87.2. Exact drawings use every body.
 */
const MIN_ROUGH_BODY = 3;

/**
 * Cost of a rough drawing's limb taking the side that none of the drawing's matched exemplars
 * give it (in proportion to their share on the other side): four plausibility priors broken
 * completely. 5% / 2 px, every third clip, 40 runs, median / mean 55.3 / 62.6 mm without (before
 * spans, `bipedSpan` in solveAuto.ts, and `takeLengths` in poseExemplars.ts): 2 →
 * 48.9 / 52.6, 4 → 47.1 / 52.4, 8 → 46.5 / 52.1, 16 → 44.9 / 51.8, 32 → 46.0 / 52.6. On exact
 * drawings any weight costs: 0.25 took the median from 0.2 to 2.2 mm, presses 0.3 → 1.5 per 100
 * frames (exemplars are other people's poses; an exact drawing is this one's).
 */
const EXEMPLAR_WEIGHT = 16;
/**
 * The same on a near-exact drawing, where it only breaks what are ties for the drawing and the
 * smoothness (a limb that stops in the picture plane and turns back, a clip that starts or ends
 * with one there). All 116 exact runs, presses per 100 frames (median) 0.68 without, weights
 * 0.0005 / 0.001 / 0.002 / 0.005 → 0.53 / 0.56 / 0.56 / 0.56, runs without any 49 → 51 / 51 / 52 /
 * 51, the median error 0.4 mm throughout (mean 2.9, 3.2 at 0.005); every third clip at 0.02
 * (against 0.2 mm and 0.33 presses): 2.1 mm and 0.67.
 */
const EXEMPLAR_TIE_WEIGHT = 0.002;

/**
 * How far, in limb lengths, the first frame's depth may stray from the rest pose's for one unit of
 * cost: a rest pose in another pose than the first drawing (a T-pose) says little about its sides.
 */
const REST_LEAN = 0.5;
/**
 * The same where the rest limb's picture lies on the first drawing's, within
 * {@link BUILT_ON_DRAWING} of its length: the skeleton was built over that drawing (the thesis'
 * way of starting), so its side is the animator's. It settles exact drawings' first frames where
 * the smoothness alone would bounce a limb that starts near the picture plane: all 116 exact runs,
 * at 0.05, presses per 100 frames (median) 0.56 → 0.53, runs without any 52 → 54, the median
 * error 0.4 → 0.3 mm (mean 2.9 → 2.6). Rough drawings rarely lie that close: 5% / 2 px and 10% /
 * 4 px, every third clip, no run changed by over 1 mm; with 0.1 of the length the tolerance, two
 * 5% runs came out worse.
 */
const BUILT_LEAN = 0.05;
const BUILT_ON_DRAWING = 0.02;

/**
 * What a prior for rough drawings (`rough`, see {@link PosePrior}) counts for on a near-exact one:
 * a hundredth, so it only settles what are ties there (a neck that leans forward or back, seen
 * straight from the side). All 116 exact runs: two changed, a bend to scoop seen orthographically
 * (the neck's twist bones mirrored over its last 100 frames: 2.0 → 0.01 mm) and a dance seen
 * from the front (0.54 → 0.42 mm); presses per 100 frames, median 0.53 → 0.50.
 */
const ROUGH_PRIOR_TIE_WEIGHT = 0.01;

/** Most limbs a rigid body's joint choice enumerates (2^n combinations per frame). */
export const MAX_RIGID_TRACKS = 8;

/**
 * The depth sign of each track in every frame, by {@link viterbiSigns}, and per track and frame
 * the margin of that choice. A lone limb has two candidates per frame, ±depth (an appendage of a
 * rigid body, such as a finger bone, with its direction in the body's frame too). Limbs that move
 * as one rigid body (a hand's knuckles, a pelvis, a bone with a twist bone beside it) are chosen
 * in two steps: first the body or its mirror image — per frame the sign combination that best
 * keeps their rest distances and handedness, and its mirror (all signs swapped), scored on the smoothness of all
 * their depths at once, so a body is never torn apart limb by limb — then each limb on its own
 * with the others held, its rest distances as a soft cost, so a limb whose depth is too small to
 * be read off the body (noise decides its sign there) follows its own smooth path. Frames that
 * say nothing about depth (a limb undrawn, or every limb drawn longer than it is) stay out of
 * the choice, bridged by divided differences, and keep the nearest frame's signs. The first
 * informative frame inherits from the rest pose, as in the thesis; priors add their costs.
 */
export function chooseSigns(problem: SolveProblem, tracks: SegmentTrack[], ctx: SignContext): { signs: Int8Array[]; margins: Float64Array[] } {
  const n = tracks.length;
  // Above NEAR_EXACT_NOISE the drawn distances between a lone limb and its anchors, or between the
  // limbs at the root (a pelvis), say less than each limb's own motion. A body of several limbs
  // further out (a chest with its neck and collar bones, a hand's knuckles) is chosen as one
  // whatever the noise: its limbs' depths read together outvote the noise of each. Accuracy bench,
  // all clips: 5% 73.6 → 71.0 mm, 10% 90.7 → 85.9, hand model 93.3 → 87.8 (exact unchanged).
  // Every third clip, also the root's body: 5% 64.2 → 62.7 mm but whole runs swung both ways by up
  // to 90 mm (mean 74.8 → 77.8, hand model 97.1 → 99.8); also the collar bones, each a lone limb
  // with its anchor: hand model 82.2 → 90.0 mm. See MIN_ROUGH_BODY for how many limbs that takes.
  const exact = tracks.every((track) => track.residual <= NEAR_EXACT_NOISE * track.length);
  const rigid = ctx.rigid && (exact || (n >= MIN_ROUGH_BODY && !ctx.rigid.atRoot)) ? ctx.rigid : null;
  if (!rigid && n > 1) {
    const each = tracks.map((track, j) => chooseSigns(problem, [track], { ...ctx, rigid: null, carried: ctx.carried && [ctx.carried[j]] }));
    return { signs: each.map((c) => c.signs[0]), margins: each.map((c) => c.margins[0]) };
  }
  if (n > MAX_RIGID_TRACKS) throw new Error(`chooseSigns: ${n} tracks, at most ${MAX_RIGID_TRACKS} are chosen together`);
  const T = tracks[0].h.length;
  const informative: number[] = [];
  for (let t = 0; t < T; t++) if (informativeAt(tracks, t)) informative.push(t);
  const K = informative.length;
  const pairs = rigid ? rigidPairs(tracks, rigid.anchors, ctx.rest) : [];
  const triples = rigid ? rigidTriples(tracks, rigid.anchors, ctx.rest) : [];
  // child[((k * n + j) * 2 + bit) * 3 + i]: track j's child at frame informative[k], depth sign bit.
  const child = new Float64Array(K * n * 6);
  for (let k = 0; k < K; k++) {
    const t = informative[k];
    for (let j = 0; j < n; j++) {
      const track = tracks[j];
      const P = ctx.positions[t][track.parent];
      const { e, d } = track;
      const h = track.h[t], half = track.half[t];
      for (let bit = 0; bit < 2; bit++) {
        const sign = bit ? -1 : 1;
        for (let i = 0; i < 3; i++) child[((k * n + j) * 2 + bit) * 3 + i] = P[i] + h * e[3 * t + i] + sign * half * d[3 * t + i];
      }
    }
  }
  // How far noise may move each child: two standard deviations of the smoothed drawing's residual
  // in the picture, and the depths those allow (near the picture plane depth is the square root
  // of a small difference, so a little noise there moves it a lot).
  const spread = new Float64Array(K * n);
  const depthNoise = new Float64Array(K * n);
  for (let k = 0; k < K; k++) {
    const t = informative[k];
    for (let j = 0; j < n; j++) {
      const track = tracks[j];
      const { length: L, residual } = track;
      const h = Math.min(track.h[t], L);
      const depthSpread = Math.max(Math.abs(depthAt(L, Math.max(0, h - 2 * residual)) - depthAt(L, h)), Math.abs(depthAt(L, h + 2 * residual) - depthAt(L, h)));
      spread[k * n + j] = Math.hypot(2 * residual, depthSpread);
      depthNoise[k * n + j] = depthSpread / 2 / track.accScale;
    }
  }
  const at = (k: number, j: number, combo: number): WorldPoint => {
    const o = ((k * n + j) * 2 + ((combo >> j) & 1)) * 3;
    return [child[o], child[o + 1], child[o + 2]];
  };
  /** A rigid distance's cost at frame k under a sign combination (bit j set: track j toward the minus side). */
  const pairTerm = (k: number, pair: RigidPair, combo: number) => {
    const b = pair.j < 0 ? ctx.positions[informative[k]][pair.anchor] : at(k, pair.j, combo);
    const sigma = Math.hypot(spread[k * n + pair.i], pair.j < 0 ? 0 : spread[k * n + pair.j], 0.01 * pair.rest);
    return ((distance(at(k, pair.i, combo), b) - pair.rest) / sigma) ** 2;
  };
  /** A handedness's cost at frame k under a sign combination. */
  const tripleTerm = (k: number, tri: RigidTriple, combo: number) => {
    const pts = ctx.positions[informative[k]];
    const J = pts[tracks[0].parent];
    const [p0, p1, p2] = tri.points;
    const a = sub(p0 < n ? at(k, p0, combo) : pts[rigid!.anchors[p0 - n]], J);
    const b = sub(p1 < n ? at(k, p1, combo) : pts[rigid!.anchors[p1 - n]], J);
    const c = sub(p2 < n ? at(k, p2, combo) : pts[rigid!.anchors[p2 - n]], J);
    const la = Math.hypot(a[0], a[1], a[2]);
    const lb = Math.hypot(b[0], b[1], b[2]);
    const lc = Math.hypot(c[0], c[1], c[2]);
    const noise0 = p0 < n ? spread[k * n + p0] : 0;
    const noise1 = p1 < n ? spread[k * n + p1] : 0;
    const noise2 = p2 < n ? spread[k * n + p2] : 0;
    const sigma = noise0 * lb * lc + noise1 * la * lc + noise2 * la * lb + 0.01 * la * lb * lc;
    return ((dot(a, cross(b, c)) - tri.rest) / sigma) ** 2;
  };
  // Each pair's and triple's cost depends on the signs of at most three tracks: worked out once
  // per frame for each of their sign patterns (bit m: the pattern's m-th point toward the minus
  // side), rather than once for each of a body's 2^n combinations.
  const pairPoints = pairs.map((pair) => (pair.j < 0 ? [pair.i] : [pair.i, pair.j]));
  const triplePoints = triples.map((tri) => tri.points.filter((p) => p < n));
  const pairCosts = new Float64Array(K * pairs.length * 4);
  const tripleCosts = new Float64Array(K * triples.length * 8);
  for (let k = 0; k < K; k++) {
    for (let q = 0; q < pairs.length; q++) {
      for (let pattern = 0; pattern < 1 << pairPoints[q].length; pattern++) pairCosts[(k * pairs.length + q) * 4 + pattern] = pairTerm(k, pairs[q], patternCombo(pairPoints[q], pattern));
    }
    for (let q = 0; q < triples.length; q++) {
      for (let pattern = 0; pattern < 1 << triplePoints[q].length; pattern++) tripleCosts[(k * triples.length + q) * 8 + pattern] = tripleTerm(k, triples[q], patternCombo(triplePoints[q], pattern));
    }
  }
  /** Rigid distances and handedness broken by a sign combination (bit j set: track j toward the minus side). */
  const rigidCost = (k: number, combo: number) => {
    let cost = 0;
    for (let q = 0; q < pairs.length; q++) cost += pairCosts[(k * pairs.length + q) * 4 + comboPattern(pairPoints[q], combo)];
    for (let q = 0; q < triples.length; q++) cost += tripleCosts[(k * triples.length + q) * 8 + comboPattern(triplePoints[q], combo)];
    return cost;
  };
  // Each limb's own cost at each frame and sign, worked out when first asked: the body's pass
  // and each limb's own pass below both ask for every one of them.
  const limbCosts = new Float64Array(2 * K * n).fill(NaN);
  const limbCost = (k: number, j: number, sign: 1 | -1) => {
    const i = 2 * (k * n + j) + (sign > 0 ? 0 : 1);
    if (Number.isNaN(limbCosts[i])) limbCosts[i] = limbCostOf(k, j, sign);
    return limbCosts[i];
  };
  /** Priors and (first frame) the rest pose's side, for track j taking `sign` at frame k. */
  const limbCostOf = (k: number, j: number, sign: 1 | -1) => {
    const track = tracks[j];
    const t = informative[k];
    let cost = 0;
    const rough = track.residual > NEAR_EXACT_NOISE * track.length;
    if (track.priors.length) {
      const dir = normalize(addScaled(scale(vecAt(track.e, t), track.h[t]), vecAt(track.d, t), sign * track.half[t]));
      for (const prior of track.priors) cost += (rough || !prior.rough ? 1 : ROUGH_PRIOR_TIE_WEIGHT) * priorCost(problem.skeleton, prior, track.parent, ctx.positions[t], dir);
    }
    const child = track.hingesBelow.length || (ctx.carried && track.residual === 0) ? at(k, j, sign > 0 ? 0 : 1 << j) : null;
    if (child && ctx.carried && track.residual === 0) cost += carriedTooLong(problem, child, ctx.carried[j], ctx.targets[t]);
    if (child && track.hingesBelow.length) cost += HINGE_LOOKAHEAD_WEIGHT * hingesBelowCost(problem, track, child, ctx.positions[t], ctx.targets[t]);
    const away = track.exemplarAway?.[t];
    if (away !== undefined && !Number.isNaN(away)) cost += (rough ? EXEMPLAR_WEIGHT : EXEMPLAR_TIE_WEIGHT) * (sign > 0 ? 1 - away : away);
    if (k === 0) cost += restLean(track, ctx.rest, t, sign);
    return cost;
  };
  const allows = (k: number, combo: number) => {
    const t = informative[k];
    for (let j = 0; j < n; j++) {
      const fixed = tracks[j].allowed[t];
      if (fixed !== 0 && fixed !== ((combo >> j) & 1 ? -1 : 1)) return false;
    }
    return true;
  };

  // The body or its mirror image.
  const full = (1 << n) - 1;
  const candidates = new Float64Array(2 * K * n);
  const pick = new Int32Array(2 * K);
  const allowedK = new Int8Array(K);
  const unary = new Float64Array(2 * K);
  const comboCost = new Float64Array(full + 1);
  for (let k = 0; k < K; k++) {
    let best = -1;
    for (let combo = 0; combo <= full; combo++) {
      comboCost[combo] = allows(k, combo) ? rigidCost(k, combo) : Infinity;
      if (comboCost[combo] < Infinity && (best < 0 || comboCost[combo] < comboCost[best])) best = combo;
    }
    let mirror = best ^ full;
    if (!allows(k, mirror)) {
      // The animator fixed some limbs: the best body with the deepest free limb mirrored.
      let pivot = -1;
      tracks.forEach((track, j) => track.allowed[informative[k]] === 0 && (pivot < 0 || track.half[informative[k]] > tracks[pivot].half[informative[k]]) && (pivot = j));
      mirror = -1;
      for (let combo = 0; pivot >= 0 && combo <= full; combo++) {
        if (((combo ^ best) >> pivot) & 1 && comboCost[combo] < Infinity && (mirror < 0 || comboCost[combo] < comboCost[mirror])) mirror = combo;
      }
    }
    if (mirror < 0) allowedK[k] = 1;
    for (let bit = 0; bit < 2; bit++) {
      const combo = bit === 0 || mirror < 0 ? best : mirror;
      pick[2 * k + bit] = combo;
      unary[2 * k + bit] = comboCost[combo];
      for (let j = 0; j < n; j++) {
        const track = tracks[j];
        const sign = (combo >> j) & 1 ? -1 : 1;
        candidates[(2 * k + bit) * n + j] = (sign * track.half[informative[k]]) / track.accScale;
        unary[2 * k + bit] += limbCost(k, j, sign);
      }
    }
  }
  // Like a rigid body, the body's frame is only read off drawings close to exact.
  const inFrame = n === 1 && tracks[0].bodyFrame && tracks[0].residual <= NEAR_EXACT_NOISE * tracks[0].length ? inBodyFrame(tracks[0], tracks[0].bodyFrame, candidates, depthNoise, informative, ctx.positions) : null;
  const times = Float64Array.from(informative, (t) => ctx.times[t]);
  const body = inFrame ? viterbiSigns(inFrame.candidates, 4, { allowed: allowedK, unary, times, noise: inFrame.noise }) : viterbiSigns(candidates, n, { allowed: allowedK, unary, times, noise: depthNoise });
  const combos = new Int32Array(K);
  for (let k = 0; k < K; k++) combos[k] = pick[2 * k + (body.signs[k] > 0 ? 0 : 1)];
  const margins = tracks.map(() => new Float64Array(T));
  for (let k = 0; k < K; k++) for (const m of margins) m[informative[k]] = body.margin[k];

  // Each limb of a body on its own, the others held.
  if (n > 1) {
    tracks.forEach((track, j) => {
      const own = new Float64Array(2 * K);
      const ownUnary = new Float64Array(2 * K);
      const ownAllowed = new Int8Array(K);
      for (let k = 0; k < K; k++) {
        const t = informative[k];
        own[2 * k] = track.half[t] / track.accScale;
        own[2 * k + 1] = -own[2 * k];
        ownAllowed[k] = track.allowed[t];
        ownUnary[2 * k] = rigidCost(k, combos[k] & ~(1 << j)) + limbCost(k, j, 1);
        ownUnary[2 * k + 1] = rigidCost(k, combos[k] | (1 << j)) + limbCost(k, j, -1);
      }
      const limb = viterbiSigns(own, 1, { allowed: ownAllowed, unary: ownUnary, times, noise: depthNoise.filter((_, i) => i % n === j) });
      for (let k = 0; k < K; k++) {
        combos[k] = limb.signs[k] > 0 ? combos[k] & ~(1 << j) : combos[k] | (1 << j);
        margins[j][informative[k]] = limb.margin[k];
      }
    });
  }

  const signs = tracks.map(() => new Int8Array(T));
  for (let k = 0; k < K; k++) for (let j = 0; j < n; j++) signs[j][informative[k]] = (combos[k] >> j) & 1 ? -1 : 1;
  // Frames left out keep the signs of the informative frame before them (after, at the start).
  let from = informative.length ? informative[0] : -1;
  for (let t = 0; t < T; t++) {
    if (signs[0][t] !== 0) from = t;
    else for (let j = 0; j < n; j++) signs[j][t] = from >= 0 ? signs[j][from] : 1;
  }
  return { signs, margins };
}

/**
 * An appendage's candidates with its direction in its body's frame beside its depth: per frame
 * and candidate, the depth (as given) and then the limb's offset from its parent along the body's
 * three axes (from the body's joint towards the parent; towards the frame's second point, made
 * perpendicular; their cross product), scaled like the depth and weighted by
 * {@link BODY_FRAME_WEIGHT}. Rigs hold fingers nearly still on the hand, while the mirror image
 * of a finger swings about in it as the hand turns. The noise of the new values is taken as the
 * depth's.
 */
function inBodyFrame(track: SegmentTrack, [joint, second]: [JointId, JointId], depths: Float64Array, depthNoise: Float64Array, informative: number[], positions: WorldPoint[][]) {
  const K = informative.length;
  const candidates = new Float64Array(8 * K);
  const noise = new Float64Array(4 * K);
  const w = BODY_FRAME_WEIGHT / track.accScale;
  for (let k = 0; k < K; k++) {
    const t = informative[k];
    const P = positions[t];
    const a = direction(P[joint], P[track.parent]);
    const toSecond = sub(P[second], P[joint]);
    const b = normalize(addScaled(toSecond, a, -dot(toSecond, a)));
    const c = cross(a, b);
    const { e, d } = track;
    for (let bit = 0; bit < 2; bit++) {
      // The candidate's own depth: a body's first candidate is its best sign pattern, which for
      // a limb with an anchor can be the minus side.
      const depth = depths[2 * k + bit] * track.accScale;
      const u: Vec3 = [track.h[t] * e[3 * t] + depth * d[3 * t], track.h[t] * e[3 * t + 1] + depth * d[3 * t + 1], track.h[t] * e[3 * t + 2] + depth * d[3 * t + 2]];
      const o = 4 * (2 * k + bit);
      candidates[o] = depths[2 * k + bit];
      candidates[o + 1] = w * dot(u, a);
      candidates[o + 2] = w * dot(u, b);
      candidates[o + 3] = w * dot(u, c);
    }
    noise[4 * k] = depthNoise[k];
    for (let i = 1; i < 4; i++) noise[4 * k + i] = BODY_FRAME_WEIGHT * depthNoise[k];
  }
  return { candidates, noise };
}

/**
 * What the first informative frame t pays for taking `sign` (the thesis: it inherits the rest
 * pose's side): the distance of its depth from the rest limb's, in units of {@link REST_LEAN}
 * times the length, or of {@link BUILT_LEAN} where the rest limb lies on the drawn one.
 */
function restLean(track: SegmentTrack, rest: WorldPoint[], t: number, sign: 1 | -1): number {
  const limb = sub(rest[track.child], rest[track.parent]);
  const d = vecAt(track.d, t);
  const restDepth = dot(limb, d);
  const offDrawing = distance(addScaled(limb, d, -restDepth), scale(vecAt(track.e, t), track.h[t]));
  const sigma = offDrawing <= BUILT_ON_DRAWING * track.length ? BUILT_LEAN : REST_LEAN;
  return ((sign * track.half[t] - restDepth) / (sigma * track.length)) ** 2;
}

/** The sign combination (bit j: track j) in which the tracks `points` take the bits of `pattern` (bit m: points[m]), the others plus. */
function patternCombo(points: number[], pattern: number): number {
  let combo = 0;
  for (let m = 0; m < points.length; m++) combo |= ((pattern >> m) & 1) << points[m];
  return combo;
}

/** The bits that the tracks `points` take in sign combination `combo`, as a pattern (see {@link patternCombo}). */
function comboPattern(points: number[], combo: number): number {
  let pattern = 0;
  for (let m = 0; m < points.length; m++) pattern |= ((combo >> points[m]) & 1) << m;
  return pattern;
}

/** Whether frame t says something about depth: every limb drawn, and one not longer than it is. */
function informativeAt(tracks: SegmentTrack[], t: number): boolean {
  let within = false;
  for (const track of tracks) {
    if (!track.drawn[t]) return false;
    if (track.h[t] <= track.length * (1 + 1e-9)) within = true;
  }
  return within;
}

/** A limb's depth magnitude at in-picture length h (0 beyond its length L). */
const depthAt = (L: number, h: number) => Math.sqrt(Math.max(0, (L - h) * (L + h)));

/**
 * How far the limbs a joint at `at` carries are drawn beyond their reach (their in-picture
 * distance: from `at` to the viewing ray through their drawn end), in units of
 * {@link CARRIED_WEIGHT}, each saturating at {@link CARRIED_SLACK} of its length; for a limb within
 * reach, what its own carried limbs cost from the better of its two depths.
 */
function carriedTooLong(problem: SolveProblem, at: WorldPoint, limbs: CarriedLimb[], targets: (PixelPoint | undefined)[]): number {
  let cost = 0;
  for (const { joint, length, carried } of limbs) {
    const target = targets[joint];
    if (!target) continue;
    const ray = pixelRay(problem.camera, target);
    const w = sub(at, ray.origin);
    const along = dot(w, ray.direction);
    const h = Math.sqrt(Math.max(0, dot(w, w) - along * along));
    if (h > length) cost += CARRIED_WEIGHT * Math.min(1, (h - length) / (CARRIED_SLACK * length));
    else if (carried.length) {
      const half = Math.sqrt((length - h) * (length + h));
      cost += Math.min(carriedTooLong(problem, addScaled(ray.origin, ray.direction, along + half), carried, targets), carriedTooLong(problem, addScaled(ray.origin, ray.direction, along - half), carried, targets));
    }
  }
  return cost;
}

/**
 * What the hinges at a track's child cost with the child at `at`: for each, the lower limb hung
 * from there towards its drawn end ({@link limbRay}, {@link convertLine}), at the better of its
 * two depths. A thigh (or upper arm) alone fits its drawing as well on either side of the picture
 * plane, and its priors say little; the knee below it can only bend backwards from one of them.
 * Its fixed flips are not read, so an animator's flip of the lower limb re-solves only what hangs
 * below it.
 */
function hingesBelowCost(problem: SolveProblem, track: SegmentTrack, at: WorldPoint, placed: WorldPoint[], targets: (PixelPoint | undefined)[]): number {
  const drawnAt = targets[track.child];
  if (!drawnAt) return 0;
  const pts = placed.slice();
  pts[track.child] = at;
  let cost = 0;
  for (const { prior, joint, length } of track.hingesBelow) {
    const target = targets[joint];
    if (!target) continue;
    const ray = limbRay(problem.camera, at, drawnAt, target);
    // Drawn too long, both flips give the one end pointing at the drawn one.
    cost += Math.min(bendCost(problem, prior, track.child, pts, ray, length, 'toward'), bendCost(problem, prior, track.child, pts, ray, length, 'away'));
  }
  return cost;
}

/** A hinge prior's cost for the lower limb hung from `pts[joint]` along `ray` at `flip` (a function, not a closure per call: see greedyFrame's `placeEnd`). */
function bendCost(problem: SolveProblem, prior: PosePrior, joint: JointId, pts: WorldPoint[], ray: Ray, length: number, flip: Flip): number {
  const at = pts[joint];
  return priorCost(problem.skeleton, prior, joint, pts, direction(at, convertLine(at, ray, length, flip).point));
}

/** A distance a rigid body keeps: between two tracks' children, or a child and an anchor (j = -1). */
interface RigidPair {
  i: number;
  j: number;
  anchor: JointId;
  rest: number;
}

/** A handedness a rigid body keeps: the signed volume its joint spans with three of its points. */
interface RigidTriple {
  /** Track indices (children), or n + i for anchor i. */
  points: [number, number, number];
  rest: number;
}

/**
 * Distances cannot tell a body from its mirror image; the signed volume of any three of its points
 * about its joint can (a rigid motion keeps it, a reflection negates it): a right hand stays right.
 * Triples nearly flat at rest (volume under 5% of the edge product) carry no handedness.
 */
function rigidTriples(tracks: SegmentTrack[], anchors: JointId[], rest: WorldPoint[]): RigidTriple[] {
  const J = rest[tracks[0].parent];
  const points = [...tracks.map((t) => t.child), ...anchors].map((j) => sub(rest[j], J));
  const out: RigidTriple[] = [];
  for (let a = 0; a < points.length; a++) {
    for (let b = a + 1; b < points.length; b++) {
      for (let c = b + 1; c < points.length; c++) {
        const volume = dot(points[a], cross(points[b], points[c]));
        const size = Math.hypot(...points[a]) * Math.hypot(...points[b]) * Math.hypot(...points[c]);
        if (Math.abs(volume) > 0.05 * size) out.push({ points: [a, b, c], rest: volume });
      }
    }
  }
  return out;
}

function rigidPairs(tracks: SegmentTrack[], anchors: JointId[], rest: WorldPoint[]): RigidPair[] {
  const pairs: RigidPair[] = [];
  tracks.forEach((ti, i) => {
    tracks.forEach((tj, j) => {
      if (j <= i) return;
      const r = distance(rest[ti.child], rest[tj.child]);
      pairs.push({ i, j, anchor: -1, rest: r });
    });
    for (const anchor of anchors) {
      const r = distance(rest[ti.child], rest[anchor]);
      pairs.push({ i, j: -1, anchor, rest: r });
    }
  });
  return pairs.filter((p) => p.rest > 0);
}

import { viewDirectionAt } from '../camera/camera.ts';
import { add, direction, dot, scale, sub, type WorldPoint } from '../math/vec3.ts';
import { oppositeFlip } from '../skeleton/pose.ts';
import type { SegmentId } from '../skeleton/skeleton.ts';
import type { SpanningTree } from '../skeleton/spanningTree.ts';
import type { FrameInput, SolveProblem } from '../solve/problem.ts';
import { priorCost, priorSegment, type PosePrior } from './posePriors.ts';
import type { AutoResult } from './solveAuto.ts';

/** The mirror is taken only where it costs at most this share of the limb's priors as chosen... */
const MIRROR_RATIO = 0.5;
/** ...and at least this much less (in the priors' units: a prior broken completely costs 4). */
const MIRROR_GAIN = 1;
/**
 * The mirror is solved for only where an estimate of it (see {@link estimatedMirror}) costs at
 * most this share: most limbs are not mirrored, and a solve costs far more than the estimate.
 */
const ESTIMATE_RATIO = 0.8;

/**
 * Re-solves the sequence with `segment`'s toward/away state given in every frame, reusing
 * `result` for everything the segment does not carry (see `AutoOptions.reuse`).
 */
export type ResolveWithFlips = (frames: FrameInput[], reuse: { result: AutoResult; segments: SegmentId[] }) => AutoResult;

/**
 * The limbs whose mirror image is worth checking: those a hinge hangs from (a thigh, an upper
 * arm). Its own motion cannot tell such a limb from its mirror image through the picture plane —
 * the mirror is exactly as smooth, crossing the plane where the limb does — so over a whole
 * sequence the choice rests on the first frame's lean; the hinge below it can tell, since
 * mirroring the thigh alone bends the knee the wrong way.
 */
export function mirrorCandidates(priors: PosePrior[]): SegmentId[] {
  const out: SegmentId[] = [];
  for (const prior of priors) if (prior.kind === 'hinge' && !out.includes(prior.upper)) out.push(prior.upper);
  return out;
}

/**
 * For each candidate limb (see {@link mirrorCandidates}) the animator has not fixed in any frame:
 * solves again with its state flipped in every frame — what the animator would get by pressing
 * flip on it throughout — and keeps that where the priors on the limb and everything it carries
 * cost clearly less: at most half as much and at least one unit less, so a near tie stays with
 * the first choice. `below[s]` flags the joints `s` carries. Diagnostics keep the first solve's
 * confidence for the limb: its mirror has the same margins.
 */
export function preferPlausibleMirrors(
  problem: SolveProblem,
  frames: FrameInput[],
  result: AutoResult,
  tree: SpanningTree,
  priors: PosePrior[],
  candidates: { segment: SegmentId; below: Uint8Array }[],
  resolve: ResolveWithFlips,
): AutoResult {
  let current = result;
  for (const { segment, below } of candidates) {
    // A limb that closes a cycle has no end of its own to mirror; one the animator fixed stays.
    if (childOf(problem, tree, segment) < 0 || frames.some((f) => f.flips?.[segment] !== undefined)) continue;
    const mine = priors.filter((prior) => below[childOf(problem, tree, priorSegment(prior))] === 1);
    const positions = current.frames.map((f) => f.pose.positions);
    const before = subtreeCost(problem, tree, mine, positions);
    if (!(before > MIRROR_GAIN)) continue;
    if (!(subtreeCost(problem, tree, mine, estimatedMirror(problem, tree, segment, below, positions)) <= ESTIMATE_RATIO * before)) continue;
    const flipped = frames.map((f, t) => {
      const flips = problem.skeleton.segments.map((_, s) => f.flips?.[s]);
      flips[segment] = oppositeFlip(current.frames[t].pose.flips[segment]);
      return { ...f, flips };
    });
    const mirror = resolve(flipped, { result: { ...current, unrefined: current.frames }, segments: [segment] });
    const after = subtreeCost(problem, tree, mine, mirror.frames.map((f) => f.pose.positions));
    if (!(after <= MIRROR_RATIO * before && before - after >= MIRROR_GAIN)) continue;
    const kept = current.diagnostics;
    current = {
      ...mirror,
      diagnostics: mirror.diagnostics.map((d, t) => ({
        ...d,
        flips: d.flips.map((f) => (f.segment === segment ? (kept[t].flips.find((k) => k.segment === segment) ?? f) : f)),
      })),
    };
  }
  return current;
}

/** The tree child of segment `s` (the end further from the root), or -1 if `s` closes a cycle. */
function childOf(problem: SolveProblem, tree: SpanningTree, s: SegmentId) {
  const { a, b } = problem.skeleton.segments[s];
  const child = tree.parent[b] === a ? b : a;
  return tree.parentSegment[child] === s ? child : -1;
}

/**
 * The mirror of `segment` without a solve: its end reflected along its viewing ray (the other
 * root, where the drawing puts it as well) and everything it carries moved with it, each limb
 * below keeping its own direction — what a solve gives exactly under an orthographic camera.
 */
function estimatedMirror(problem: SolveProblem, tree: SpanningTree, segment: SegmentId, below: Uint8Array, positions: WorldPoint[][]): WorldPoint[][] {
  const child = childOf(problem, tree, segment);
  const parent = tree.parent[child];
  return positions.map((pts) => {
    const d = viewDirectionAt(problem.camera, pts[child]);
    const shift = scale(d, -2 * dot(sub(pts[child], pts[parent]), d));
    return pts.map((p, j) => (below[j] ? add(p, shift) : p));
  });
}

/** The priors' cost summed over every frame. */
function subtreeCost(problem: SolveProblem, tree: SpanningTree, priors: PosePrior[], positions: WorldPoint[][]): number {
  let cost = 0;
  for (const prior of priors) {
    const child = childOf(problem, tree, priorSegment(prior));
    const parent = tree.parent[child];
    for (const pts of positions) cost += priorCost(problem.skeleton, prior, parent, pts, direction(pts[parent], pts[child]));
  }
  return cost;
}

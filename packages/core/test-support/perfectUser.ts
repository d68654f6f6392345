/**
 * A perfect animator fixing `auto`'s toward/away choices the way the app lets one: a press fixes
 * one limb's flip in one frame (R), or over a range of frames (the pose panel's "Flip over
 * frames", Shift+R), as a hard constraint, and the sequence is solved again around it (`reuse`),
 * until no choice that matters is wrong.
 */
import { oppositeFlip, type Flip } from '../src/skeleton/pose.ts';
import type { JointId, SegmentId } from '../src/skeleton/skeleton.ts';
import { spanningTree } from '../src/skeleton/spanningTree.ts';
import { solveAuto, type AutoOptions, type AutoResult } from '../src/sequence/solveAuto.ts';
import type { FrameInput, SolveProblem } from '../src/solve/problem.ts';

/**
 * What one press fixes: the limb in one frame (`frame`: where its first wrong run is farthest out
 * of the picture plane, set to the truth), or over that whole run (`run`: from its first wrong
 * frame to its last, each frame set to the other side of where the solve put it — what the app's
 * range flip does; frames within the run whose choice does not matter flip too).
 */
export type PressReach = 'frame' | 'run';

/** What {@link pressUntilRight} did: the presses, and the solve after the last of them. */
export interface PerfectPresses {
  presses: number;
  result: AutoResult;
}

/**
 * Presses flips as a perfect animator would until every choice whose two solutions lie more than
 * `gap` apart (the segment's child end, as `auto`'s diagnostics measure it) agrees with `truth`:
 * the wrong limb nearest `root` first (the longer of siblings first, so a bone goes before its
 * twist bone), at its first wrong run, over the `reach` of one press ({@link PressReach}).
 * Each press is followed by a re-solve that reuses the last result, as the app's is. The presses
 * are chosen without the sequence refinement, which never moves a limb through the picture plane
 * and so leaves every choice as it was; the final result has it if `options` ask for it.
 * Every press fixes at least one wrong frame, right, so the presses end after at most one per
 * frame and segment.
 */
export function pressUntilRight(problem: SolveProblem, drawn: FrameInput[], truth: Flip[][], gap: number, root: JointId, options: Partial<AutoOptions>, reach: PressReach = 'frame'): PerfectPresses {
  const { skeleton } = problem;
  const frames = drawn.map((f) => ({ ...f, flips: f.flips?.slice() ?? new Array<Flip | undefined>(skeleton.segments.length) }));
  const order = pressOrder(problem, root);
  const choosing = { ...options, refineSequence: false };
  let result = solveAuto(problem, frames, choosing);
  let presses = 0;
  for (;;) {
    const segment = firstWrong(result, frames, truth, gap, order);
    if (segment === null) break;
    const run = firstWrongRun(result, frames, truth, gap, segment);
    if (reach === 'frame') frames[run.worst].flips[segment] = truth[run.worst][segment];
    else for (let t = run.from; t <= run.to; t++) frames[t].flips[segment] ??= oppositeFlip(result.frames[t].pose.flips[segment]);
    presses++;
    result = solveAuto(problem, frames, { ...choosing, reuse: { result, segments: [segment] } });
  }
  if (options.refineSequence !== false) result = solveAuto(problem, frames, options);
  return { presses, result };
}

/** Per segment, its place in the order presses go in: by its child's depth in the tree from `root`, then longest first. */
function pressOrder(problem: SolveProblem, root: JointId): Int32Array {
  const { skeleton } = problem;
  const tree = spanningTree(skeleton, root);
  const depth = new Int32Array(skeleton.joints.length);
  for (const j of tree.order) depth[j] = tree.parent[j] < 0 ? 0 : depth[tree.parent[j]] + 1;
  const children = tree.order.filter((j) => tree.parentSegment[j] >= 0);
  const length = (j: number) => skeleton.segments[tree.parentSegment[j]].length;
  children.sort((a, b) => depth[a] - depth[b] || length(b) - length(a));
  const rank = new Int32Array(skeleton.segments.length).fill(skeleton.segments.length);
  children.forEach((j, i) => (rank[tree.parentSegment[j]] = i));
  return rank;
}

/** Whether segment s's choice in frame t matters, is free and is wrong. */
function wrongAt(result: AutoResult, frames: FrameInput[], truth: Flip[][], gap: number, t: number, s: SegmentId, rootGap: number): boolean {
  return rootGap > gap && frames[t].flips?.[s] === undefined && result.frames[t].pose.flips[s] !== truth[t][s];
}

/** The wrong segment that comes first in `order`, or null if none is wrong. */
function firstWrong(result: AutoResult, frames: FrameInput[], truth: Flip[][], gap: number, order: Int32Array): SegmentId | null {
  let best: SegmentId | null = null;
  result.diagnostics.forEach((d, t) => {
    for (const { segment, rootGap } of d.flips) {
      if ((best === null || order[segment] < order[best]) && wrongAt(result, frames, truth, gap, t, segment, rootGap)) best = segment;
    }
  });
  return best;
}

/**
 * Segment s's first run of wrong choices (frames that do not matter do not end it): its first and
 * last wrong frames, and the frame between where its gap is largest.
 */
function firstWrongRun(result: AutoResult, frames: FrameInput[], truth: Flip[][], gap: number, s: SegmentId): { from: number; to: number; worst: number } {
  let from = -1;
  let to = -1;
  let worst = -1;
  let widest = 0;
  for (let t = 0; t < frames.length; t++) {
    const rootGap = result.diagnostics[t].flips.find((f) => f.segment === s)?.rootGap ?? 0;
    if (rootGap <= gap) continue;
    if (wrongAt(result, frames, truth, gap, t, s, rootGap)) {
      if (from < 0) from = t;
      to = t;
      if (rootGap > widest) [worst, widest] = [t, rootGap];
    } else if (from >= 0) break;
  }
  return { from, to, worst };
}

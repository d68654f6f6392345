import { distance, type WorldPoint } from '../math/vec3.ts';
import { oppositeFlip, type Pose } from '../skeleton/pose.ts';
import type { JointId, SegmentId } from '../skeleton/skeleton.ts';
import type { SpanningTree } from '../skeleton/spanningTree.ts';
import { greedyFrame } from '../solve/greedyFrame.ts';
import type { FrameInput, SolveProblem } from '../solve/problem.ts';
import { flagSubtrees } from './solveTree.ts';

/** Most limbs between a root and a pinned joint whose sides are tried together (2^k placements). */
const MAX_PATH = 8;
/**
 * Most placements tried in one frame, fewest limbs turned first: each is a whole greedy frame, and
 * a 400-joint tree with 40 pins a frame took 79 s for 200 frames trying every combination (4.8 s
 * without). A single pin's path of three limbs (hips to ankle) needs 7.
 */
const MAX_TRIALS = 64;
/** The masks of `k` bits but 0, fewest bits set first. */
const masksByCount = (k: number) => Array.from({ length: (1 << k) - 1 }, (_, i) => i + 1).sort((a, b) => bitCount(a) - bitCount(b) || a - b);
const bitCount = (m: number) => {
  let n = 0;
  for (; m; m &= m - 1) n++;
  return n;
};

/**
 * The positions of `pose` (a frame placed from its parts' roots, as the walk does) with the limbs between the
 * root and each joint pinned in `frame` (not a root, `tree`'s path to it free of the animator's
 * flips) turned to the sides that bring the joint nearest its pin, the limbs below placed again
 * from there (the thesis' conversion, greedy): a pin says which way the limbs leading to it point,
 * which the walk, choosing each limb's side from the drawing over time, does not read, and the
 * refine that then meets the pin stays on the side it starts from (an exact biped, root free, its
 * left ankle pinned every third frame: 4.6 px off there). Unchanged where the pose's own sides
 * come nearest.
 */
export function pinnedSides(problem: SolveProblem, tree: SpanningTree, pose: Pose, frame: FrameInput): WorldPoint[] {
  let positions = pose.positions;
  // Each pin starts from the sides the pins before it chose: two pins on one branch (both wrists
  // below the spine) share limbs, and starting again from the walk's undid the first (15.8 px).
  let flips = pose.flips;
  let trials = MAX_TRIALS;
  frame.pins?.forEach((pin, j) => {
    if (!pin || tree.parent[j] < 0) return;
    const path: SegmentId[] = [];
    let top: JointId = j;
    for (let k = j; tree.parent[k] >= 0; k = tree.parent[k]) {
      top = k;
      const s = tree.parentSegment[k];
      if (frame.flips?.[s] === undefined) path.push(s);
    }
    if (!path.length || path.length > MAX_PATH) return;
    // Placed from the roots alone, so the path is placed from one end.
    const pins = positions.map((p, i): WorldPoint | undefined => (tree.parent[i] < 0 ? p : undefined));
    let nearest = distance(positions[j], pin);
    let found: { positions: WorldPoint[]; flips: Pose['flips'] } | null = null;
    for (const mask of masksByCount(path.length)) {
      if (trials-- <= 0) break;
      const sides = [...flips];
      path.forEach((s, i) => {
        if (mask & (1 << i)) sides[s] = oppositeFlip(sides[s]);
      });
      const trial = greedyFrame(problem, { pose: { positions, flips }, targets: [] }, { ...frame, pins, flips: sides }).pose.positions;
      const d = distance(trial[j], pin);
      if (d < nearest) (nearest = d), (found = { positions: trial, flips: sides });
    }
    if (!found) return;
    flips = found.flips;
    const below = flagSubtrees(tree, [top], new Uint8Array(positions.length));
    positions = positions.map((p, i) => (below[i] ? found!.positions[i] : p));
  });
  return positions;
}

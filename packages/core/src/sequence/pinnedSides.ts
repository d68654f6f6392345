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
    let found: WorldPoint[] | null = null;
    for (let mask = 1; mask < 1 << path.length; mask++) {
      const sides = [...pose.flips];
      path.forEach((s, i) => {
        if (mask & (1 << i)) sides[s] = oppositeFlip(sides[s]);
      });
      const trial = greedyFrame(problem, { pose: { positions, flips: pose.flips }, targets: [] }, { ...frame, pins, flips: sides }).pose.positions;
      const d = distance(trial[j], pin);
      if (d < nearest) (nearest = d), (found = trial);
    }
    if (!found) return;
    const below = flagSubtrees(tree, [top], new Uint8Array(positions.length));
    positions = positions.map((p, i) => (below[i] ? found![i] : p));
  });
  return positions;
}

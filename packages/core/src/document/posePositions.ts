import type { Vec3, WorldPoint } from '../math/vec3.ts';
import { restPositions, type JointId } from '../skeleton/skeleton.ts';
import type { SkeletonView } from './documentSkeleton.ts';

/**
 * A stored pose's 3D position of every point of `view`, by joint index, from `positions` (the
 * pose's, by point id). A point the pose lacks — one added to the skeleton after the drawing was
 * posed — hangs from a posed neighbour at its rest offset, so its segment keeps its length; one
 * with no posed point in reach (a new part of its own) stands where it was built. Null when the
 * pose places none of the skeleton's points: it is no pose of this skeleton.
 */
export function posePositions(view: SkeletonView, positions: Readonly<Record<string, Vec3>>): WorldPoint[] | null {
  const { joints, segments } = view.skeleton;
  const out: (WorldPoint | undefined)[] = view.pointIds.map((id) => {
    const p = positions[id];
    return p ? [p[0], p[1], p[2]] : undefined;
  });
  const queue = out.flatMap((p, j) => (p ? [j] : []));
  if (!queue.length) return null;
  // Every export and every shown frame reads a pose: the usual complete one costs no search.
  if (queue.length === out.length) return out as WorldPoint[];
  const neighbours: JointId[][] = joints.map(() => []);
  for (const s of segments) {
    neighbours[s.a].push(s.b);
    neighbours[s.b].push(s.a);
  }
  // Breadth first from the posed points, so a new point hangs from the nearest one.
  for (let k = 0; k < queue.length; k++) {
    const j = queue[k];
    const at = out[j]!;
    for (const other of neighbours[j]) {
      if (out[other]) continue;
      const from = joints[j].rest;
      const to = joints[other].rest;
      out[other] = [at[0] + to[0] - from[0], at[1] + to[1] - from[1], at[2] + to[2] - from[2]];
      queue.push(other);
    }
  }
  const rest = restPositions(view.skeleton);
  return out.map((p, j) => p ?? rest[j]);
}

import type { WorldPoint } from '../math/vec3.ts';
import type { Skeleton } from '../skeleton/skeleton.ts';

/**
 * A skeleton's motion as exporters take it: per frame, every joint's world position (indexed by
 * joint id, scene units, +Y up) and the playback rate.
 */
export interface JointMotion {
  frames: WorldPoint[][];
  /** Frames per second, > 0. */
  fps: number;
}

/**
 * Throws a sentence naming the first problem that would make an export meaningless: a bad frame
 * rate, a frame with the wrong number of positions, or a non-finite coordinate (rest or frame).
 * Exporters take data the app or a reader already validated, so a problem here is a bug.
 */
export function checkMotion(who: string, skeleton: Skeleton, motion: JointMotion): void {
  if (!(Number.isFinite(motion.fps) && motion.fps > 0)) throw new Error(`${who}: fps must be a positive number, got ${motion.fps}`);
  const n = skeleton.joints.length;
  skeleton.joints.forEach((j) => {
    if (!j.rest.every(Number.isFinite)) throw new Error(`${who}: joint "${j.name}" has a non-finite rest position`);
  });
  motion.frames.forEach((pos, f) => {
    if (pos.length !== n) throw new Error(`${who}: frame ${f} has ${pos.length} positions for ${n} joints`);
    pos.forEach((p, j) => {
      if (!(p.length === 3 && p.every(Number.isFinite))) {
        throw new Error(`${who}: frame ${f}, joint "${skeleton.joints[j].name}": position is not three finite numbers`);
      }
    });
  });
}

/** Height of the rest pose's bounding box along +Y (the figure's height), or its largest side if flat. */
export function figureHeight(skeleton: Skeleton): number {
  if (skeleton.joints.length === 0) return 0;
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const j of skeleton.joints) {
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], j.rest[k]);
      hi[k] = Math.max(hi[k], j.rest[k]);
    }
  }
  const h = hi[1] - lo[1];
  return h > 0 ? h : Math.max(hi[0] - lo[0], hi[2] - lo[2]);
}

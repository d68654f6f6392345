import type { WorldPoint } from '../math/vec3.ts';

/**
 * A segment's toward/away state, by the lift format's definition for segment `a>b`: `toward`
 * means `b` is nearer the camera than the point of b's viewing ray nearest to `a`.
 */
export type Flip = 'toward' | 'away';

/** The skeleton in one frame: every joint's 3D position and every segment's toward/away state. */
export interface Pose {
  /** By joint id. */
  positions: WorldPoint[];
  /** By segment id. */
  flips: Flip[];
}

export const oppositeFlip = (f: Flip): Flip => (f === 'toward' ? 'away' : 'toward');

import type { PixelPoint } from '../math/vec3.ts';

/** A skeleton point as the viewer sees it: its screen position and depth (null when off screen or behind the camera). */
export interface ScreenPoint {
  pixel: PixelPoint | null;
  /** Distance from the viewer; breaks ties between points drawn on top of each other. */
  depth?: number;
}

/**
 * Point gravity (the thesis' rubber band that locks onto nodes): the index of the point whose
 * screen position is nearest to `cursor` and within `radius` pixels, or null when none is. Of
 * points equally near on screen the one nearer the viewer wins, then the lower index; indices in
 * `exclude` (the segment's own start point, say) are skipped.
 */
export function pointGravity(points: readonly ScreenPoint[], cursor: PixelPoint, radius: number, exclude: ReadonlySet<number> = new Set()): number | null {
  let best: number | null = null;
  let bestD = Infinity;
  let bestDepth = Infinity;
  points.forEach((p, i) => {
    if (!p.pixel || exclude.has(i)) return;
    const d = Math.hypot(p.pixel[0] - cursor[0], p.pixel[1] - cursor[1]);
    if (d > radius) return;
    const depth = p.depth ?? 0;
    if (d < bestD || (d === bestD && depth < bestDepth)) {
      best = i;
      bestD = d;
      bestDepth = depth;
    }
  });
  return best;
}

import { projectPoint, type CameraFrame } from '../camera/camera.ts';
import { distance, type PixelPoint, type WorldPoint } from '../math/vec3.ts';
import type { Skeleton } from '../skeleton/skeleton.ts';
import type { StrainedSegment } from './problem.ts';

/** Relative length error above which a segment counts as strained. */
export const STRAIN_TOLERANCE = 1e-9;

/**
 * Pixel distance between a joint's projection and its drawn point. A perspective point at or
 * behind the eye has no image; it counts as the image diagonal, so residuals stay finite.
 */
export function pixelError(camera: CameraFrame, p: WorldPoint, target: PixelPoint): number {
  const q = projectPoint(camera, p);
  if (!q) return Math.hypot(camera.camera.width, camera.camera.height);
  return Math.hypot(q[0] - target[0], q[1] - target[1]);
}

/** RMS pixel distance over the drawn joints (0 when none is drawn). */
export function residualPx(camera: CameraFrame, positions: WorldPoint[], targets: (PixelPoint | undefined)[]): number {
  let sum = 0;
  let count = 0;
  for (let i = 0; i < positions.length; i++) {
    const t = targets[i];
    if (!t) continue;
    const e = pixelError(camera, positions[i], t);
    sum += e * e;
    count++;
  }
  return count ? Math.sqrt(sum / count) : 0;
}

/** Segments whose current length differs from the rest length by more than {@link STRAIN_TOLERANCE}. */
export function strainedSegments(skeleton: Skeleton, positions: WorldPoint[]): StrainedSegment[] {
  const out: StrainedSegment[] = [];
  skeleton.segments.forEach((seg, s) => {
    const l = distance(positions[seg.a], positions[seg.b]);
    if (Math.abs(l - seg.length) > STRAIN_TOLERANCE * Math.max(seg.length, 1e-12)) out.push({ segment: s, length: l });
  });
  return out;
}

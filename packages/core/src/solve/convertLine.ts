import type { CameraFrame, Ray } from '../camera/camera.ts';
import { viewDirectionAt } from '../camera/camera.ts';
import type { WorldPoint } from '../math/vec3.ts';
import type { Flip } from '../skeleton/pose.ts';

/** How a free end was placed: on one of two roots, on the single tangent root, or as close as the length allows. */
export type ConvertKind = 'two-roots' | 'tangent' | 'too-long';

/**
 * Root offsets below this fraction of the length count as the tangent case. A limb drawn exactly in
 * the screen plane gets an offset of about sqrt(2 * rounding) ≈ 1e-8 of its length from rounding
 * alone: the depth of an in-plane limb is ill-conditioned by nature, not by the formula.
 */
export const TANGENT_RELATIVE = 1e-6;

export interface ConvertedEnd {
  point: WorldPoint;
  kind: ConvertKind;
  /** Depth gap between the two roots along the ray (0 when tangent or too long): how much the flip matters. */
  rootGap: number;
}

/**
 * The thesis' NewConvertLine: places a segment's free end on its viewing ray at distance `length`
 * from the fixed end. The roots of |O + t d - A|^2 = L^2 are t = t_c ± sqrt(L^2 - h^2), where t_c is
 * the ray parameter nearest A and h the distance from A to the ray. In orthographic view this is
 * the thesis' alpha = acos(L_drawn / L_true); in perspective it is the ray–sphere intersection.
 *
 * Numerics: h is measured directly from the nearest point (not as |w|^2 - t_c^2) and the root offset
 * as sqrt((L - h)(L + h)), so a limb lying in the screen plane (h ≈ L) keeps all its digits.
 *
 * `toward` takes the root nearer the viewer. A drawn line longer than the limb has no root: the end
 * is put at distance L from A towards the nearest ray point, so the limb points at the drawn end.
 *
 * Assumes `ray.direction` is unit length.
 */
export function convertLine(fixed: WorldPoint, ray: Ray, length: number, flip: Flip): ConvertedEnd {
  const o = ray.origin;
  const d = ray.direction;
  const tc = (fixed[0] - o[0]) * d[0] + (fixed[1] - o[1]) * d[1] + (fixed[2] - o[2]) * d[2];
  const cx = o[0] + d[0] * tc - fixed[0];
  const cy = o[1] + d[1] * tc - fixed[1];
  const cz = o[2] + d[2] * tc - fixed[2];
  const h = Math.sqrt(cx * cx + cy * cy + cz * cz);
  if (h > length) {
    const k = length / h;
    // A drawn length over by rounding alone is the tangent case, not a limb that stops following.
    const kind = h - length > TANGENT_RELATIVE * TANGENT_RELATIVE * length ? 'too-long' : 'tangent';
    return { point: [fixed[0] + cx * k, fixed[1] + cy * k, fixed[2] + cz * k], kind, rootGap: 0 };
  }
  const half = Math.sqrt((length - h) * (length + h));
  const t = flip === 'toward' ? tc - half : tc + half;
  return {
    point: [o[0] + d[0] * t, o[1] + d[1] * t, o[2] + d[2] * t],
    kind: half > TANGENT_RELATIVE * length ? 'two-roots' : 'tangent',
    rootGap: 2 * half,
  };
}

/**
 * The toward/away state of segment a>b by the lift format's definition: `toward` when b is nearer
 * the viewer than the point of b's viewing ray nearest to a, i.e. (b - a) · view(b) < 0.
 * Returns `null` when the segment lies in the screen plane to within `tolerance` (scene units),
 * where the state is a matter of choice, not of geometry.
 */
export function flipOf(frame: CameraFrame, a: WorldPoint, b: WorldPoint, tolerance: number): Flip | null {
  const depth = segmentDepth(frame, a, b);
  if (Math.abs(depth) <= tolerance) return null;
  return depth < 0 ? 'toward' : 'away';
}

/** How far b lies beyond the point of its viewing ray nearest to a: (b − a) · view(b), scene units. */
export function segmentDepth(frame: CameraFrame, a: WorldPoint, b: WorldPoint): number {
  const v = viewDirectionAt(frame, b);
  return (b[0] - a[0]) * v[0] + (b[1] - a[1]) * v[1] + (b[2] - a[2]) * v[2];
}

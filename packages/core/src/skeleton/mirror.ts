import { dot, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
import type { Plane } from './skeleton.ts';

/**
 * Signed distance of `p` from the plane, in scene units: positive on the side the normal points
 * to. The normal need not be unit length; a zero normal gives NaN (a programmer error — planes
 * from files are validated to have a non-zero normal).
 */
export function planeDistance(plane: Plane, p: WorldPoint): number {
  const n = plane.normal;
  return dot(sub(p, plane.point), n) / Math.sqrt(dot(n, n));
}

/** The point of the plane nearest to `p` (its orthogonal projection). */
export function projectOntoPlane(plane: Plane, p: WorldPoint): WorldPoint {
  const n = plane.normal;
  const t = dot(sub(p, plane.point), n) / dot(n, n);
  return [p[0] - t * n[0], p[1] - t * n[1], p[2] - t * n[2]];
}

/**
 * The mirror image of `p` across the plane: `p - 2 ((p - q) · n / |n|²) n`. Points on the plane
 * stay where they are; mirroring twice gives `p` back (up to rounding).
 */
export function mirrorPoint(plane: Plane, p: WorldPoint): WorldPoint {
  const n = plane.normal;
  const t = (2 * dot(sub(p, plane.point), n)) / dot(n, n);
  return [p[0] - t * n[0], p[1] - t * n[1], p[2] - t * n[2]];
}

/** The mirror image of a direction (a plane normal, say): the reflection without the offset. */
export function mirrorDirection(plane: Plane, d: Vec3): Vec3 {
  const n = plane.normal;
  const t = (2 * dot(d, n)) / dot(n, n);
  return [d[0] - t * n[0], d[1] - t * n[1], d[2] - t * n[2]];
}

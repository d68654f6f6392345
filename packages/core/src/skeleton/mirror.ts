import type { Ray } from '../camera/camera.ts';
import { addScaled, dot, sub, type Vec3, type WorldPoint } from '../math/vec3.ts';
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

/** Where a ray meets a plane: the point and its ray parameter (negative: behind the ray's origin). */
export interface RayPlaneHit {
  point: WorldPoint;
  /** Distance along the ray's unit direction from its origin to `point`, in scene units. */
  t: number;
}

/**
 * Where the line of `ray` meets the plane (`origin + t · direction`, t = n · (q − origin) / n · d),
 * or null when the ray runs parallel to it: the cosine between direction and normal at most 1e-12.
 * One threshold for every caller, and the solver's own zero for directions (flipTolerance,
 * lengthFloor and greedy's depth keep use 1e-12 as well, so plane locks behave as before). Grid
 * picking used 1e-9; a ray between the two meets the plane at least 1e9 times its origin's
 * distance from the plane away, so unless the eye sits in the grid's plane it still misses the
 * grid (as `outside` now, not `parallel`).
 * A hit behind the origin (t < 0) is returned too: a plane lock takes it, a grid pick refuses it.
 * Assumes `ray.direction` is unit length (pixelRay's are); the normal need not be.
 */
export function rayPlane(ray: Ray, plane: Plane): RayPlaneHit | null {
  const n = plane.normal;
  const nd = dot(n, ray.direction);
  if (!(Math.abs(nd) > 1e-12 * Math.sqrt(dot(n, n)))) return null;
  const t = dot(n, sub(plane.point, ray.origin)) / nd;
  return { point: addScaled(ray.origin, ray.direction, t), t };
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

import { anyPerpendicular, cross, dot, length, normalize, type Vec3 } from './vec3.ts';

/** Below this sine of the angle between two unit vectors, opposite ones count as exactly opposite. */
const OPPOSITE = 1e-12;

/**
 * The logarithm map of the unit sphere: the tangent vector at unit `base` that points along the
 * great circle towards unit `to`, as long as the angle between them (radians, 0..π). Exactly
 * opposite vectors have no one great circle; the turn then heads along the first of `hints`
 * with a component perpendicular to `base` (the circle through the hint), else along
 * {@link anyPerpendicular} — a choice that is always the same for the same inputs.
 */
export function sphereLog(base: Vec3, to: Vec3, hints: readonly Vec3[] = []): Vec3 {
  const c = dot(base, to);
  const v: Vec3 = [to[0] - c * base[0], to[1] - c * base[1], to[2] - c * base[2]];
  // |base × to| is the sine without the cancellation of |to − c·base| near ±1.
  const s = length(cross(base, to));
  const angle = Math.atan2(s, c);
  if (!areOpposite(base, to)) {
    const lv = length(v);
    return lv > 0 ? [(v[0] * angle) / lv, (v[1] * angle) / lv, (v[2] * angle) / lv] : [0, 0, 0];
  }
  const dir = perpendicularTowards(base, hints);
  return [dir[0] * angle, dir[1] * angle, dir[2] * angle];
}

/** Whether unit vectors `a` and `b` are exactly opposite, to rounding: no one great circle joins them. */
export function areOpposite(a: Vec3, b: Vec3): boolean {
  return dot(a, b) < 0 && length(cross(a, b)) <= OPPOSITE;
}

/** The exponential map of the unit sphere: walk from unit `base` along tangent `v` by |v| radians (renormalised against rounding). */
export function sphereExp(base: Vec3, v: Vec3): Vec3 {
  const angle = length(v);
  if (angle === 0) return normalize(base);
  const k = Math.sin(angle) / angle;
  const cs = Math.cos(angle);
  return normalize([base[0] * cs + v[0] * k, base[1] * cs + v[1] * k, base[2] * cs + v[2] * k]);
}

/** Spherical linear interpolation from unit `a` (u = 0) to unit `b` (u = 1) at constant angular speed; `hints` as in {@link sphereLog}. */
export function slerp(a: Vec3, b: Vec3, u: number, hints: readonly Vec3[] = []): Vec3 {
  const v = sphereLog(a, b, hints);
  return sphereExp(a, [v[0] * u, v[1] * u, v[2] * u]);
}

/**
 * Shoemake's (1985) spherical Bézier curve through unit control points `q0`..`q3` at u in 0..1:
 * de Casteljau's construction with slerps for the lerps, so every point is a unit vector and
 * controls on one great circle evenly spaced give an even turn along it.
 */
export function sphereBezier(q0: Vec3, q1: Vec3, q2: Vec3, q3: Vec3, u: number, hints: readonly Vec3[] = []): Vec3 {
  const a = slerp(q0, q1, u, hints);
  const b = slerp(q1, q2, u, hints);
  const c = slerp(q2, q3, u, hints);
  return slerp(slerp(a, b, u, hints), slerp(b, c, u, hints), u, hints);
}

function perpendicularTowards(base: Vec3, hints: readonly Vec3[]): Vec3 {
  for (const h of hints) {
    const c = dot(base, h);
    const p: Vec3 = [h[0] - c * base[0], h[1] - c * base[1], h[2] - c * base[2]];
    if (length(p) > OPPOSITE * Math.max(1, length(h))) return normalize(p);
  }
  return anyPerpendicular(base);
}

import { cross, dot, type Vec3 } from './vec3.ts';

/**
 * Unit quaternions as plain `[x, y, z, w]` tuples — glTF's component order — rotating
 * right-handed world vectors by `v' = q v q*`.
 */
export type Quat = [number, number, number, number];

/** Angles in degrees, for file formats (BVH) that speak degrees. */
export type Degrees = number;

/** Euler orders as BVH CHANNELS lists them: `'ZXY'` means `R = Rz · Rx · Ry` (Z applied last). */
export type EulerOrder = 'ZXY' | 'ZYX';

/** The rotation that leaves every vector where it is. */
export const quatIdentity = (): Quat => [0, 0, 0, 1];

/** The product `a · b`: rotating by the result rotates by `b` first, then by `a`. */
export function quatMultiply(a: Quat, b: Quat): Quat {
  const [ax, ay, az, aw] = a;
  const [bx, by, bz, bw] = b;
  return [
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
    aw * bw - ax * bx - ay * by - az * bz,
  ];
}

/** The inverse of a unit quaternion. */
export const quatConjugate = (q: Quat): Quat => [-q[0], -q[1], -q[2], q[3]];

/** Four-component dot product: the cosine of half the angle between two unit rotations (up to sign). */
export const quatDot = (a: Quat, b: Quat): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];

/** Rescales to unit length; the zero quaternion becomes the identity rather than NaN. */
export function quatNormalize(q: Quat): Quat {
  const l = Math.sqrt(quatDot(q, q));
  return l > 0 ? [q[0] / l, q[1] / l, q[2] / l, q[3] / l] : quatIdentity();
}

/** `q` or `-q` (the same rotation), whichever lies in the hemisphere of `reference`. */
export const quatNearest = (q: Quat, reference: Quat): Quat =>
  quatDot(q, reference) < 0 ? [-q[0], -q[1], -q[2], -q[3]] : q;

/** Rotates `v` by the unit quaternion `q` (the expanded form of q v q*). */
export function quatRotate(q: Quat, v: Vec3): Vec3 {
  const [x, y, z, w] = q;
  // t = 2 (q.xyz × v); v' = v + w t + q.xyz × t
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

/** Rotation by `angle` radians about the unit vector `axis`. */
export function quatFromAxisAngle(axis: Vec3, angle: number): Quat {
  const s = Math.sin(angle / 2);
  return [axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)];
}

/**
 * The minimal (swing-only) rotation taking unit vector `from` onto unit vector `to`. For exactly
 * opposite vectors the axis is undetermined; `fallbackAxis` (unit, perpendicular to `from`) is used.
 * Assumes both inputs are unit length.
 */
export function quatFromTo(from: Vec3, to: Vec3, fallbackAxis: Vec3): Quat {
  // Half-angle form q ∝ (from × to, 1 + from·to), evaluated through s = from + to: for unit inputs
  // from × s = from × to and |s|²/2 = 1 + from·to, and neither cancels when the vectors are
  // nearly opposite (1 + from·to would lose every digit there).
  const s: Vec3 = [from[0] + to[0], from[1] + to[1], from[2] + to[2]];
  const a = cross(from, s);
  const w = dot(s, s) / 2;
  if (dot(a, a) + w * w < 1e-300) return [fallbackAxis[0], fallbackAxis[1], fallbackAxis[2], 0];
  return quatNormalize([a[0], a[1], a[2], w]);
}

/**
 * The rotation whose matrix has the given orthonormal columns (images of the x, y and z axes).
 * Shepperd's method: pick the largest diagonal combination to avoid cancellation.
 */
export function quatFromBasis(xAxis: Vec3, yAxis: Vec3, zAxis: Vec3): Quat {
  const [m00, m10, m20] = xAxis;
  const [m01, m11, m21] = yAxis;
  const [m02, m12, m22] = zAxis;
  const trace = m00 + m11 + m22;
  let q: Quat;
  if (trace > 0) {
    const s = 0.5 / Math.sqrt(trace + 1);
    q = [(m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s];
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    q = [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s];
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    q = [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s];
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    q = [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s];
  }
  return quatNormalize(q);
}

/** Row-major 3×3 rotation matrix of a unit quaternion. */
export function quatToMatrix(q: Quat): [Vec3, Vec3, Vec3] {
  const [x, y, z, w] = q;
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}

const DEG = Math.PI / 180;
const X: Vec3 = [1, 0, 0];
const Y: Vec3 = [0, 1, 0];
const Z: Vec3 = [0, 0, 1];

/** The rotation `R = R1(a1) · R2(a2) · R3(a3)` for the order's three axes, angles in degrees. */
export function quatFromEuler(angles: [Degrees, Degrees, Degrees], order: EulerOrder): Quat {
  const axes = order === 'ZXY' ? [Z, X, Y] : [Z, Y, X];
  let q = quatIdentity();
  for (let i = 0; i < 3; i++) q = quatMultiply(q, quatFromAxisAngle(axes[i], angles[i] * DEG));
  return q;
}

/**
 * Euler angles in degrees, in the order's own sequence (`'ZXY'` gives `[z, x, y]`), such that
 * {@link quatFromEuler} rebuilds the rotation. The middle angle lies in [-90, 90]. The middle
 * angle uses atan2 against the row/column norm rather than asin, so precision holds near the
 * ±90° gimbal lock (formulas: Shoemake, "Euler angle conversion", Graphics Gems IV).
 */
export function quatToEuler(q: Quat, order: EulerOrder): [Degrees, Degrees, Degrees] {
  const m = quatToMatrix(q);
  if (order === 'ZXY') {
    // R = Rz Rx Ry: m21 = sin x, m01 = -cos x sin z, m11 = cos x cos z, m20 = -cos x sin y, m22 = cos x cos y.
    const cx = Math.hypot(m[0][1], m[1][1]);
    const x = Math.atan2(m[2][1], cx);
    if (cx > 1e-9) return [Math.atan2(-m[0][1], m[1][1]) / DEG, x / DEG, Math.atan2(-m[2][0], m[2][2]) / DEG];
    // Gimbal lock: only z ± y is determined; put it all in z.
    return [Math.atan2(m[1][0], m[0][0]) / DEG, x / DEG, 0];
  }
  // R = Rz Ry Rx: m20 = -sin y, m10 = cos y sin z, m00 = cos y cos z, m21 = cos y sin x, m22 = cos y cos x.
  const cy = Math.hypot(m[0][0], m[1][0]);
  const y = Math.atan2(-m[2][0], cy);
  if (cy > 1e-9) return [Math.atan2(m[1][0], m[0][0]) / DEG, y / DEG, Math.atan2(m[2][1], m[2][2]) / DEG];
  return [Math.atan2(-m[0][1], m[1][1]) / DEG, y / DEG, 0];
}

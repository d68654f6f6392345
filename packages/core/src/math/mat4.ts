import { quatFromAxisAngle, quatFromBasis, quatMultiply, quatToMatrix, type Quat } from './quat.ts';
import type { Vec3 } from './vec3.ts';

/**
 * A 4x4 affine matrix as 16 numbers in column-major order (glTF's and three.js' `elements`
 * order): element (row r, column c) is `m[4 * c + r]`, the translation is `m[12..14]`.
 */
export type Mat4 = number[];

/** The matrix that changes nothing. */
export const mat4Identity = (): Mat4 => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

/** The product `a · b`: applying the result applies `b` first, then `a`. */
export function mat4Multiply(a: Mat4, b: Mat4): Mat4 {
  const out = new Array<number>(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      out[4 * c + r] = a[r] * b[4 * c] + a[4 + r] * b[4 * c + 1] + a[8 + r] * b[4 * c + 2] + a[12 + r] * b[4 * c + 3];
    }
  }
  return out;
}

/** `T(t) · R(q) · S(s)`: scale, then rotate by the unit quaternion, then translate. */
export function mat4Compose(t: Vec3, q: Quat, s: Vec3): Mat4 {
  const r = quatToMatrix(q);
  return [
    r[0][0] * s[0], r[1][0] * s[0], r[2][0] * s[0], 0,
    r[0][1] * s[1], r[1][1] * s[1], r[2][1] * s[1], 0,
    r[0][2] * s[2], r[1][2] * s[2], r[2][2] * s[2], 0,
    t[0], t[1], t[2], 1,
  ];
}

/** The rigid motion taking point `from` to `to` while rotating by `q` about it: `T(to) · R(q) · T(−from)`. */
export function mat4RigidAbout(from: Vec3, q: Quat, to: Vec3): Mat4 {
  const m = mat4Compose([0, 0, 0], q, [1, 1, 1]);
  const r = mat4TransformVector(m, from);
  m[12] = to[0] - r[0];
  m[13] = to[1] - r[1];
  m[14] = to[2] - r[2];
  return m;
}

/** Applies the matrix to a point (w = 1). */
export function mat4TransformPoint(m: Mat4, p: Vec3): Vec3 {
  return [
    m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
    m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
    m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14],
  ];
}

/** Applies the matrix to a direction (w = 0: no translation). */
export function mat4TransformVector(m: Mat4, v: Vec3): Vec3 {
  return [m[0] * v[0] + m[4] * v[1] + m[8] * v[2], m[1] * v[0] + m[5] * v[1] + m[9] * v[2], m[2] * v[0] + m[6] * v[1] + m[10] * v[2]];
}

/** The inverse of an affine matrix (general 3x3 part); throws for a singular one (a zero scale). */
export function mat4InvertAffine(m: Mat4): Mat4 {
  const [a, b, c, , d, e, f, , g, h, i] = m;
  // Columns (a b c), (d e f), (g h i); inverse by cofactors.
  const A = e * i - f * h;
  const B = f * g - d * i;
  const C = d * h - e * g;
  const det = a * A + b * B + c * C;
  if (!(Math.abs(det) > 1e-300)) throw new Error('mat4InvertAffine: the matrix is singular (a zero scale?)');
  const inv = [
    A / det, (c * h - b * i) / det, (b * f - c * e) / det, 0,
    B / det, (a * i - c * g) / det, (c * d - a * f) / det, 0,
    C / det, (b * g - a * h) / det, (a * e - b * d) / det, 0,
    0, 0, 0, 1,
  ];
  const t = mat4TransformVector(inv, [m[12], m[13], m[14]]);
  inv[12] = -t[0];
  inv[13] = -t[1];
  inv[14] = -t[2];
  return inv;
}

const DEG = Math.PI / 180;

/** Euler angles in degrees in three.js order `'XYZ'`: `R = Rx · Ry · Rz` (Z applied first). */
export function quatFromEulerXYZ(degrees: Vec3): Quat {
  const qx = quatFromAxisAngle([1, 0, 0], degrees[0] * DEG);
  const qy = quatFromAxisAngle([0, 1, 0], degrees[1] * DEG);
  const qz = quatFromAxisAngle([0, 0, 1], degrees[2] * DEG);
  return quatMultiply(quatMultiply(qx, qy), qz);
}

/**
 * Splits an affine matrix without shear into translation, rotation and (positive, unless the
 * matrix mirrors: then the x scale is negative) scale. Shear, which only a non-uniformly scaled
 * parent of a rotated child produces, is not representable and is dropped.
 */
export function mat4Decompose(m: Mat4): { translation: Vec3; rotation: Quat; scale: Vec3 } {
  const cols: Vec3[] = [
    [m[0], m[1], m[2]],
    [m[4], m[5], m[6]],
    [m[8], m[9], m[10]],
  ];
  const s = cols.map((c) => Math.hypot(c[0], c[1], c[2])) as Vec3;
  const det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[4] * (m[1] * m[10] - m[2] * m[9]) + m[8] * (m[1] * m[6] - m[2] * m[5]);
  if (det < 0) s[0] = -s[0];
  const u = cols.map((c, k) => (s[k] !== 0 ? [c[0] / s[k], c[1] / s[k], c[2] / s[k]] : [k === 0 ? 1 : 0, k === 1 ? 1 : 0, k === 2 ? 1 : 0])) as Vec3[];
  return { translation: [m[12], m[13], m[14]], rotation: quatFromBasis(u[0], u[1], u[2]), scale: s };
}

/**
 * Euler angles in degrees, three.js order `'XYZ'`, such that {@link quatFromEulerXYZ} rebuilds
 * the rotation; the middle (y) angle lies in [−90, 90]. From R = Rx · Ry · Rz: m02 = sin y,
 * m12 = −sin x cos y, m22 = cos x cos y, m01 = −cos y sin z, m00 = cos y cos z.
 */
export function eulerXYZFromQuat(q: Quat): Vec3 {
  const m = quatToMatrix(q);
  const cy = Math.hypot(m[0][0], m[0][1]);
  const y = Math.atan2(m[0][2], cy);
  if (cy > 1e-9) return [Math.atan2(-m[1][2], m[2][2]) / DEG, y / DEG, Math.atan2(-m[0][1], m[0][0]) / DEG];
  // Gimbal lock: only x ± z is determined; put it all in x.
  return [Math.atan2(m[2][1], m[1][1]) / DEG, y / DEG, 0];
}

/**
 * Small, allocation-light 3-vector helpers over plain tuples.
 *
 * Spaces get their own names: a {@link WorldPoint} is metres (or the scene's unit) in the
 * right-handed, +Y-up world; a {@link PixelPoint} is image pixels, origin top-left, +v down.
 * The tuple lengths differ, so the compiler refuses a pixel where a world point is expected.
 */

/** A 3-vector in world space (position or direction). */
export type Vec3 = [number, number, number];
/** A position in world space, in scene units (metres by convention). */
export type WorldPoint = Vec3;
/** A position in image space: [u, v] pixels, origin at the top-left, +v down. */
export type PixelPoint = [number, number];

export const add = (a: Vec3, b: Vec3): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a: Vec3, s: number): Vec3 => [a[0] * s, a[1] * s, a[2] * s];
/** a + b * s */
export const addScaled = (a: Vec3, b: Vec3, s: number): Vec3 => [
  a[0] + b[0] * s,
  a[1] + b[1] * s,
  a[2] + b[2] * s,
];
export const dot = (a: Vec3, b: Vec3): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a: Vec3, b: Vec3): Vec3 => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
/** Euclidean length; uses hypot-free sqrt since inputs are finite scene coordinates. */
export const length = (a: Vec3): number => Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
export const distance = (a: Vec3, b: Vec3): number => {
  const x = a[0] - b[0];
  const y = a[1] - b[1];
  const z = a[2] - b[2];
  return Math.sqrt(x * x + y * y + z * z);
};
/** Unit vector along `a`; the zero vector stays zero rather than becoming NaN. */
export const normalize = (a: Vec3): Vec3 => {
  const l = length(a);
  return l > 0 ? [a[0] / l, a[1] / l, a[2] / l] : [0, 0, 0];
};
/** Unit vector from `from` to `to`, zero where they coincide: normalize(sub(to, from)) without the difference's tuple. */
export const direction = (from: Vec3, to: Vec3): Vec3 => {
  const x = to[0] - from[0];
  const y = to[1] - from[1];
  const z = to[2] - from[2];
  const l = Math.sqrt(x * x + y * y + z * z);
  return l > 0 ? [x / l, y / l, z / l] : [0, 0, 0];
};
export const isFiniteVec = (a: readonly number[]): boolean => a.every(Number.isFinite);
/** Linear interpolation a + (b - a) * t. */
export const lerp = (a: Vec3, b: Vec3, t: number): Vec3 => [
  a[0] + (b[0] - a[0]) * t,
  a[1] + (b[1] - a[1]) * t,
  a[2] + (b[2] - a[2]) * t,
];
/** Any unit vector perpendicular to the unit vector `a`. */
export const anyPerpendicular = (a: Vec3): Vec3 =>
  normalize(Math.abs(a[0]) < 0.9 ? cross(a, [1, 0, 0]) : cross(a, [0, 1, 0]));

/**
 * Largest size of a coordinate (metres, or pixels) the solver and the exporters accept: a billion
 * is far beyond any scene or image, while squaring a number near 1e155 overflows a double, as
 * distances do on the way.
 */
export const COORDINATE_LIMIT = 1e9;
/** What a file reader says of a coordinate beyond {@link COORDINATE_LIMIT}. */
export const coordinateTooLarge = (value: unknown): string => `expected a coordinate of at most 1e9 in size, got ${value}`;

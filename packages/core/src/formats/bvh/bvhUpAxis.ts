import type { Vec3 } from '../../math/vec3.ts';

/** The up axes a BVH file may have. Flipbook3D's world is +Y up (glTF's convention); Blender and 3ds Max write +Z up. */
export const BVH_UP_AXES = ['Y', 'Z'] as const;
/** One of {@link BVH_UP_AXES}: the axis a BVH file's figure stands along. */
export type BvhUpAxis = (typeof BVH_UP_AXES)[number];

type Rows = readonly [Vec3, Vec3, Vec3];

/**
 * Row-major rotation from world axes to a file's axes, by up axis. Z up is a quarter turn about
 * +X (right-handed), so world (x, y, z) is file (x, −z, y): up +Y becomes +Z, and the figure's
 * front (+Z, towards the drawing camera) becomes −Y. Its entries are 0 and ±1, so turning a
 * point either way is exact.
 */
const WORLD_TO_FILE: Record<BvhUpAxis, Rows> = {
  Y: [
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1],
  ],
  Z: [
    [1, 0, 0],
    [0, 0, -1],
    [0, 1, 0],
  ],
};

/** A world point (+Y up) in the axes of a BVH file whose up axis is `up`. */
export function toBvhAxes(p: Vec3, up: BvhUpAxis): Vec3 {
  const r = WORLD_TO_FILE[up];
  return [r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2], r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2], r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2]];
}

/** A point in the axes of a BVH file whose up axis is `up`, in world axes (+Y up): the inverse of {@link toBvhAxes}. */
export function fromBvhAxes(p: Vec3, up: BvhUpAxis): Vec3 {
  // A rotation's inverse is its transpose.
  const r = WORLD_TO_FILE[up];
  return [r[0][0] * p[0] + r[1][0] * p[1] + r[2][0] * p[2], r[0][1] * p[0] + r[1][1] * p[1] + r[2][1] * p[2], r[0][2] * p[0] + r[1][2] * p[1] + r[2][2] * p[2]];
}

import { describe, expect, it } from 'vitest';
import { quatFromAxisAngle, quatRotate } from '../../math/quat.ts';
import type { Vec3 } from '../../math/vec3.ts';
import { BVH_UP_AXES, fromBvhAxes, toBvhAxes } from './bvhUpAxis.ts';

const points: Vec3[] = [
  [0, 0, 0],
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
  [0.1, -2.5e-7, 1.7],
  [-123.456, 7.89e-3, 1e9],
];

describe('BVH up axes', () => {
  it('leaves a Y-up file alone and writes world (x, y, z) as (x, -z, y) in a Z-up one', () => {
    for (const p of points) {
      expect(toBvhAxes(p, 'Y')).toEqual(p);
      expect(toBvhAxes(p, 'Z')).toEqual([p[0], -p[2] + 0, p[1]]);
    }
    expect(toBvhAxes([0, 1, 0], 'Z')).toEqual([0, 0, 1]);
  });

  it('is the quarter turn about +X, a proper rotation (no mirror)', () => {
    const q = quatFromAxisAngle([1, 0, 0], Math.PI / 2);
    for (const p of points) {
      const turned = quatRotate(q, p);
      toBvhAxes(p, 'Z').forEach((v, i) => expect(v).toBeCloseTo(turned[i], 6));
    }
  });

  it('turns back exactly: fromBvhAxes undoes toBvhAxes either way round (a zero may come back as -0)', () => {
    for (const up of BVH_UP_AXES) {
      for (const p of points) {
        expect(fromBvhAxes(toBvhAxes(p, up), up).map((v) => v + 0)).toEqual(p);
        expect(toBvhAxes(fromBvhAxes(p, up), up).map((v) => v + 0)).toEqual(p);
      }
    }
  });
});

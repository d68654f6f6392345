import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import {
  quatDot,
  quatFromAxisAngle,
  quatFromBasis,
  quatFromEuler,
  quatFromTo,
  quatMultiply,
  quatNormalize,
  quatRotate,
  quatToEuler,
  quatToMatrix,
  type EulerOrder,
  type Quat,
} from './quat.ts';
import { anyPerpendicular, normalize, type Vec3 } from './vec3.ts';

const unit = fc
  .tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }))
  .filter((v) => Math.hypot(...v) > 1e-3)
  .map((v) => normalize(v as Vec3));
const rotation = fc
  .tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }))
  .filter((q) => Math.hypot(...q) > 1e-3)
  .map((q) => quatNormalize(q as Quat));
/** Same rotation: q and -q agree. */
const sameRotation = (a: Quat, b: Quat) => 1 - Math.abs(quatDot(a, b));

describe('quaternions', () => {
  it('rotate x by a quarter turn about z onto y', () => {
    expectVecClose(quatRotate(quatFromAxisAngle([0, 0, 1], Math.PI / 2), [1, 0, 0]), [0, 1, 0], 1e-15);
  });

  it('compose right to left: (a·b) v = a (b v)', () => {
    fc.assert(
      fc.property(rotation, rotation, unit, (a, b, v) => {
        expectVecClose(quatRotate(quatMultiply(a, b), v), quatRotate(a, quatRotate(b, v)), 1e-12);
      }),
      { seed: 1 },
    );
  });

  it('quatFromTo turns `from` onto `to` about their common normal, and a half turn about the fallback axis', () => {
    fc.assert(
      fc.property(unit, unit, (a, b) => {
        const q = quatFromTo(a, b, anyPerpendicular(a));
        expectVecClose(quatRotate(q, a), b, 1e-9);
      }),
      { seed: 2 },
    );
    expectVecClose(quatFromTo([1, 0, 0], [-1, 0, 0], [0, 1, 0]), [0, 1, 0, 0], 0);
    // 1e-9 rad short of opposite, where 1 + cos would have lost every digit.
    const nearly = normalize([-1, 1e-9, 0]);
    expectVecClose(quatRotate(quatFromTo([1, 0, 0], nearly, [0, 0, 1]), [1, 0, 0]), nearly, 1e-15);
    expectVecClose(quatRotate(quatFromTo([0, 1, 0], [1, 0, 0], [0, 0, 1]), [0, 0, 1]), [0, 0, 1], 1e-15);
  });

  it('quatFromBasis rebuilds the rotation whose columns it is given', () => {
    fc.assert(
      fc.property(rotation, (q) => {
        const m = quatToMatrix(q);
        const col = (k: number): Vec3 => [m[0][k], m[1][k], m[2][k]];
        expect(sameRotation(quatFromBasis(col(0), col(1), col(2)), q)).toBeLessThan(1e-12);
      }),
      { seed: 3 },
    );
  });

  it.each(['ZXY', 'ZYX'] as EulerOrder[])('%s Euler angles rebuild the same rotation, also at and near gimbal lock', (order) => {
    fc.assert(
      fc.property(rotation, (q) => {
        expect(sameRotation(quatFromEuler(quatToEuler(q, order), order), q)).toBeLessThan(1e-12);
      }),
      { seed: 4 },
    );
    for (const middle of [90, -90, 89.9999999, -89.99999]) {
      const q = quatFromEuler([30, middle, -40], order);
      expect(sameRotation(quatFromEuler(quatToEuler(q, order), order), q)).toBeLessThan(1e-12);
    }
  });

  it('reads ZXY angles in channel order: R = Rz(z) Rx(x) Ry(y)', () => {
    const q = quatFromEuler([10, 20, 30], 'ZXY');
    const byHand = quatMultiply(
      quatMultiply(quatFromAxisAngle([0, 0, 1], (10 * Math.PI) / 180), quatFromAxisAngle([1, 0, 0], (20 * Math.PI) / 180)),
      quatFromAxisAngle([0, 1, 0], (30 * Math.PI) / 180),
    );
    expectVecClose(q, byHand, 1e-15);
    expectVecClose(quatToEuler(q, 'ZXY'), [10, 20, 30], 1e-12);
  });
});

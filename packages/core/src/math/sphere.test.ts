import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { areOpposite, slerp, sphereBezier, sphereExp, sphereLog } from './sphere.ts';
import { dot, length, normalize, type Vec3 } from './vec3.ts';

const unit = fc
  .tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }))
  .filter((v) => Math.hypot(...v) > 1e-2)
  .map((v) => normalize(v as Vec3));

describe('the unit sphere’s log and exp maps', () => {
  it('gives the tangent towards the other vector, as long as the angle', () => {
    expectVecClose(sphereLog([1, 0, 0], [0, 1, 0]), [0, Math.PI / 2, 0], 1e-15);
    expectVecClose(sphereLog([1, 0, 0], [1, 0, 0]), [0, 0, 0], 0);
  });

  it('turns exactly opposite vectors towards the first hint with a perpendicular part, else any perpendicular', () => {
    expectVecClose(sphereLog([0, 1, 0], [0, -1, 0], [[0, 5, 0], [2, 3, 0]]), [Math.PI, 0, 0], 1e-15);
    const v = sphereLog([0, 1, 0], [0, -1, 0]);
    expect(length(v)).toBeCloseTo(Math.PI, 15);
    expect(dot(v, [0, 1, 0])).toBe(0);
  });

  it('calls vectors opposite only when exactly so, to rounding', () => {
    expect(areOpposite([0, 1, 0], [0, -1, 0])).toBe(true);
    expect(areOpposite([1, 0, 0], [-1, 1e-16, 0])).toBe(true);
    expect(areOpposite([1, 0, 0], [-1, 1e-9, 0])).toBe(false);
    expect(areOpposite([1, 0, 0], [1, 0, 0])).toBe(false);
  });

  it('walks back to the other vector: exp(base, log(base, to)) = to', () => {
    fc.assert(
      fc.property(unit, unit, (a, b) => expectVecClose(sphereExp(a, sphereLog(a, b)), b, 1e-12)),
      { seed: 3 },
    );
  });

  it('slerps at constant angular speed, and a Bézier with even controls on one great circle turns evenly', () => {
    const s = Math.SQRT1_2;
    expectVecClose(slerp([1, 0, 0], [0, 1, 0], 0.5), [s, s, 0], 1e-15);
    const at = (deg: number): Vec3 => [Math.cos((deg * Math.PI) / 180), Math.sin((deg * Math.PI) / 180), 0];
    for (const u of [0, 0.1, 0.5, 0.77, 1]) expectVecClose(sphereBezier(at(0), at(50), at(100), at(150), u), at(150 * u), 1e-12, `u=${u}`);
  });
});

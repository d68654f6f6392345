import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { hermite } from './hermite.ts';

describe('cubic Hermite interpolation', () => {
  it('starts on the first value and ends on the second, whatever the tangents', () => {
    expect(hermite(0, [1, -2], [50, 7], [3, 4], [-9, 11])).toEqual([1, -2]);
    expect(hermite(1, [1, -2], [50, 7], [3, 4], [-9, 11])).toEqual([3, 4]);
  });

  it('gives the hand-computed midpoint: half of each value plus an eighth of the tangent difference', () => {
    // h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8 at u = 1/2.
    expect(hermite(0.5, [0, 10], [4, 0], [2, 20], [-4, 8])).toEqual([2, 14]);
  });

  it('gives the hand-computed value at a quarter, with and without tangents', () => {
    // h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64 at u = 1/4.
    expect(hermite(0.25, [1], [0], [3], [0])).toEqual([1.3125]);
    expect(hermite(0.25, [1], [8], [3], [8])).toEqual([2.0625]);
  });

  it('moves along the chord at constant speed when both tangents are the chord', () => {
    const v = fc.double({ min: -100, max: 100, noNaN: true });
    fc.assert(
      fc.property(v, v, fc.double({ min: 0, max: 1, noNaN: true }), (a, b, u) => {
        expectVecClose(hermite(u, [a], [b - a], [b], [b - a]), [a + (b - a) * u], 1e-12);
      }),
      { seed: 71 },
    );
  });

  it('reproduces any cubic from its values and slopes at 0 and 1', () => {
    const c = fc.double({ min: -10, max: 10, noNaN: true });
    fc.assert(
      fc.property(c, c, c, c, fc.double({ min: 0, max: 1, noNaN: true }), (c0, c1, c2, c3, u) => {
        const f = (x: number) => c0 + c1 * x + c2 * x * x + c3 * x * x * x;
        const df = (x: number) => c1 + 2 * c2 * x + 3 * c3 * x * x;
        expectVecClose(hermite(u, [f(0)], [df(0)], [f(1)], [df(1)]), [f(u)], 1e-12);
      }),
      { seed: 72 },
    );
  });
});

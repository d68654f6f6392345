import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { bandedCholesky } from './bandedCholesky.ts';
import { denseSolve } from '../../test-support/denseSolve.ts';

/** The lower band of a dense symmetric matrix, in bandedCholesky's layout. */
function lowerBand(A: number[][], w: number): Float64Array {
  const n = A.length;
  const bands = new Float64Array(n * (w + 1));
  for (let i = 0; i < n; i++) for (let k = 0; k <= w && k <= i; k++) bands[i * (w + 1) + k] = A[i][i - k];
  return bands;
}

describe('bandedCholesky (symmetric positive-definite banded solve)', () => {
  it('solves a 1x1 system and refuses a zero pivot', () => {
    const b = Float64Array.of(6);
    expect(bandedCholesky(Float64Array.of(4, 0), 1, b)).toBe(true);
    expect(b[0]).toBe(1.5);
    expect(bandedCholesky(Float64Array.of(0), 0, Float64Array.of(1))).toBe(false);
  });

  it('solves the second-difference system [2 −1; −1 2 −1; −1 2] z = (1, 0, 1) exactly: z = (1, 1, 1)', () => {
    const A = [
      [2, -1, 0],
      [-1, 2, -1],
      [0, -1, 2],
    ];
    const b = Float64Array.of(1, 0, 1);
    expect(bandedCholesky(lowerBand(A, 1), 1, b)).toBe(true);
    b.forEach((z) => expect(z).toBeCloseTo(1, 14));
  });

  it('refuses a symmetric matrix that is not positive definite', () => {
    const A = [
      [1, 2],
      [2, 1],
    ];
    expect(bandedCholesky(lowerBand(A, 1), 1, Float64Array.of(1, 1))).toBe(false);
  });

  it('agrees with dense elimination on random positive-definite banded systems', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 1, max: 30 }),
        fc.integer({ min: 0, max: 6 }),
        fc.array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: 30 * 7 + 30, maxLength: 30 * 7 + 30 }),
        (n, w, values) => {
          // A = B Bᵀ + I with B lower-banded of half-width ⌊w/2⌋: symmetric, positive definite, band ≤ w.
          const half = w >> 1;
          const B = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (j <= i && i - j <= half ? values[(i * 7 + (i - j)) % values.length] : 0)));
          const A = B.map((_, i) => B.map((__, j) => B[i].reduce((s, v, k) => s + v * B[j][k], i === j ? 1 : 0)));
          const rhs = Array.from({ length: n }, (_, i) => values[(values.length - 1 - i) % values.length]);
          const z = Float64Array.from(rhs);
          expect(bandedCholesky(lowerBand(A, w), w, z)).toBe(true);
          const reference = denseSolve(A, rhs);
          z.forEach((v, i) => expect(Math.abs(v - reference[i])).toBeLessThan(1e-10));
        },
      ),
      { seed: 20261213, numRuns: 200 },
    );
  });
});

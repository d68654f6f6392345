import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { whittakerSmooth } from './whittakerSmooth.ts';
import { denseSolve } from '../../test-support/denseSolve.ts';

/** Dense reference: solves (W + λ DᵀD) z = W y by Gaussian elimination. */
function dense(y: number[], w: number[], lambda: number): number[] {
  const n = y.length;
  const A = Array.from({ length: n }, () => new Array<number>(n).fill(0));
  for (let i = 0; i < n; i++) A[i][i] += w[i];
  for (let k = 0; k + 2 < n; k++) {
    const c = [1, -2, 1];
    for (let a = 0; a < 3; a++) for (let b = 0; b < 3; b++) A[k + a][k + b] += lambda * c[a] * c[b];
  }
  return denseSolve(A, y.map((v, i) => w[i] * v));
}

describe('whittakerSmooth', () => {
  it('leaves a straight line untouched: the second-difference penalty does not see it', () => {
    const y = Array.from({ length: 20 }, (_, i) => 3 - 0.5 * i);
    const z = whittakerSmooth(y, y.map(() => 1), 1e6);
    z.forEach((v, i) => expect(v).toBeCloseTo(y[i], 9));
  });

  it('bridges a gap of zero-weight samples with a straight line between its neighbours', () => {
    const y = [0, 1, 2, 99, 99, 5, 6];
    const z = whittakerSmooth(y, [1, 1, 1, 0, 0, 1, 1], 1e-3);
    expect(z[3]).toBeCloseTo(3, 3);
    expect(z[4]).toBeCloseTo(4, 3);
  });

  it('agrees with a dense solve of the normal equations on random data', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: -10, max: 10, noNaN: true }), { minLength: 3, maxLength: 30 }),
        fc.double({ min: 1e-3, max: 1e3, noNaN: true }),
        (y, lambda) => {
          const w = y.map((_, i) => (i % 4 === 1 ? 0 : 1 + (i % 3)));
          const z = whittakerSmooth(y, w, lambda);
          dense(y, w, lambda).forEach((v, i) => expect(Math.abs(z[i] - v)).toBeLessThan(1e-7 * (1 + Math.abs(v))));
        },
      ),
      { seed: 3, numRuns: 200 },
    );
  });
});

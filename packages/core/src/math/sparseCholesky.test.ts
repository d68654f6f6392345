import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { denseSolve } from '../../test-support/denseSolve.ts';
import { planElimination, solvePlanned, type EliminationPlan } from './sparseCholesky.ts';

/**
 * S = J Jᵀ for constraint-like rows: row r touches joints `touches[r]` (one or two of them) with a
 * random 3-vector each, as a skeleton's length rows touch a segment's two ends. Returned dense, and
 * as a plan with its values (an entry for each pair of rows sharing a joint).
 */
function constraintGram(touches: number[][], grads: number[][][]): { dense: number[][]; plan: EliminationPlan; values: Float64Array } {
  const m = touches.length;
  const dense = Array.from({ length: m }, () => new Array<number>(m).fill(0));
  const edges: [number, number][] = [];
  for (let r = 0; r < m; r++) {
    for (let q = r; q < m; q++) {
      let s = 0;
      touches[r].forEach((jr, a) => touches[q].forEach((jq, c) => jr === jq && (s += grads[r][a].reduce((acc, x, i) => acc + x * grads[q][c][i], 0))));
      if (s === 0) continue;
      dense[r][q] = dense[q][r] = s;
      if (q !== r) edges.push([r, q]);
    }
  }
  const plan = planElimination(m, edges);
  const values = new Float64Array(plan.slots);
  for (let r = 0; r < m; r++) for (let q = r; q < m; q++) if (dense[r][q] !== 0) values[plan.slotOf(r, q)] = dense[r][q];
  return { dense, plan, values };
}

const vec3 = fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }));

/** A random tree of `joints` joints (each joint after the first hangs from an earlier one): its segments as joint pairs. */
const tree = (joints: number) => fc.array(fc.nat(), { minLength: joints - 1, maxLength: joints - 1 }).map((picks) => picks.map((p, i) => [p % (i + 1), i + 1]));

describe('planElimination and solvePlanned (sparse LDLᵀ in minimum-degree order)', () => {
  it('solves a diagonal system and one 2x2 coupling exactly', () => {
    const plan = planElimination(3, [[1, 2]]);
    const values = new Float64Array(plan.slots);
    values.set([2, 4, 3]);
    values[plan.slotOf(2, 1)] = 1;
    // 4 x1 + x2 = 9 and x1 + 3 x2 = 7: x1 = 20/11, x2 = 19/11.
    const x = solvePlanned(plan, values, Float64Array.of(6, 9, 7));
    expect(x[0]).toBeCloseTo(3, 14);
    expect(x[1]).toBeCloseTo(20 / 11, 14);
    expect(x[2]).toBeCloseTo(19 / 11, 14);
  });

  it('agrees with dense elimination on the systems of random trees (property)', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 2, max: 40 }).chain((n) => fc.tuple(tree(n), fc.array(fc.tuple(vec3, vec3), { minLength: n - 1, maxLength: n - 1 }), fc.array(fc.double({ min: -10, max: 10, noNaN: true }), { minLength: n - 1, maxLength: n - 1 }))),
        ([segments, grads, b]) => {
          // A push along x keeps every gradient clear of zero, so J Jᵀ is well conditioned.
          const { dense, plan, values } = constraintGram(segments, grads.map(([u, v]) => [u, v].map((g) => g.map((x, i) => x + (i === 0 ? 1.5 : 0)))));
          const x = solvePlanned(plan, values, Float64Array.from(b));
          const want = denseSolve(dense, b);
          const scale = Math.max(1, ...want.map(Math.abs));
          want.forEach((w, i) => expect(Math.abs(x[i] - w)).toBeLessThan(1e-7 * scale));
        },
      ),
      { numRuns: 200 },
    );
  });

  it('takes a redundant row as absent and still solves a consistent system (a rigid loop)', () => {
    // Rows 0 and 2 are the same constraint: S is singular. b in S's range: x must satisfy S x = b.
    const grads = [
      [[1, 0, 0], [-1, 0, 0]],
      [[0, 1, 0], [0, -1, 0]],
      [[1, 0, 0], [-1, 0, 0]],
    ];
    const { dense, plan, values } = constraintGram([[0, 1], [1, 2], [0, 1]], grads);
    const y = [0.3, -0.7, 0.2];
    const b = dense.map((row) => row.reduce((acc, v, j) => acc + v * y[j], 0));
    const x = solvePlanned(plan, values, Float64Array.from(b));
    dense.forEach((row, i) => expect(row.reduce((acc, v, j) => acc + v * x[j], 0)).toBeCloseTo(b[i], 12));
    expect([x[0], x[2]]).toContain(0);
  });

  it('fills nothing in on a tree: minimum degree takes leaf segments first', () => {
    // A star of four segments at one joint and a chain of two below one of them, the chain's
    // middle listed first (eliminated first, it would couple its neighbours, which share no
    // joint): every pattern entry pairs segments that share a joint, and so does every slot made.
    const segments = [[4, 5], [0, 1], [0, 2], [0, 3], [0, 4], [5, 6]];
    const { plan } = constraintGram(segments, segments.map(() => [[1, 0.2, 0], [-1, 0.3, 0.1]]));
    const share = (r: number, q: number) => segments[r].some((j) => segments[q].includes(j));
    let offDiagonal = 0;
    for (let r = 0; r < segments.length; r++) for (let q = r + 1; q < segments.length; q++) if (share(r, q)) offDiagonal++;
    expect(plan.slots).toBe(segments.length + offDiagonal);
  });
});

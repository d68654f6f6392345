import { describe, expect, it } from 'vitest';
import type { PixelPoint } from '../math/vec3.ts';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { makeProblem } from '../solve/problem.ts';
import { FRONT_ORTHO } from '../../test-support/cameraFixtures.ts';
import { drawnExtentsPx } from './drawnExtent.ts';

// Two figures of two joints each: parts 0 (a, b) and 1 (c, d).
const problem = makeProblem(
  makeSkeleton({
    joints: [
      { name: 'a', rest: [0, 0, 0] },
      { name: 'b', rest: [0, 1, 0] },
      { name: 'c', rest: [2, 0, 0] },
      { name: 'd', rest: [2, 1, 0] },
    ],
    segments: [
      ['a', 'b'],
      ['c', 'd'],
    ],
  }),
  FRONT_ORTHO,
);

describe('drawnExtentsPx (how large each figure is drawn)', () => {
  it('is 0 for a part with no point drawn, or one', () => {
    expect(Array.from(drawnExtentsPx(problem, []))).toEqual([0, 0]);
    expect(Array.from(drawnExtentsPx(problem, [[10, 10], undefined, [50, 50]]))).toEqual([0, 0]);
  });

  it("is the diagonal of the box around each part's drawn points, the other parts' aside", () => {
    const targets: PixelPoint[] = [[10, 20], [40, 60], [500, 500], [500, 510]];
    expect(Array.from(drawnExtentsPx(problem, targets))).toEqual([50, 10]);
  });
});

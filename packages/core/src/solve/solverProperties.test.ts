import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { distance } from '../math/vec3.ts';
import { arbCamera, arbSkeleton, arbTargets } from '../../test-support/randomScenes.ts';
import { lengthFloor, lengthTolerance } from './frameDiagnostics.ts';
import { greedyFrame } from './greedyFrame.ts';
import { makeProblem } from './problem.ts';
import { refineFrame } from './refineFrame.ts';
import { restFrame } from './solveSequence.ts';

const scene = (cycles: boolean) =>
  fc
    .tuple(arbSkeleton({ cycles }), arbCamera)
    .chain(([skeleton, camera]) => fc.tuple(fc.constant(skeleton), fc.constant(camera), arbTargets(skeleton.joints.length)));


describe('solver properties over random skeletons, cameras and drawings', () => {
  it('greedy never produces NaN or Infinity and keeps the length of every segment it placed', () => {
    fc.assert(
      fc.property(scene(true), ([skeleton, camera, targets]) => {
        const problem = makeProblem(skeleton, camera);
        const sol = greedyFrame(problem, restFrame(problem), { targets });
        for (const p of sol.pose.positions) expect(p.every(Number.isFinite)).toBe(true);
        expect(Number.isFinite(sol.residualPx)).toBe(true);
        skeleton.segments.forEach((seg, s) => {
          if (sol.placedBy[s] === null) return;
          const [a, b] = [sol.pose.positions[seg.a], sol.pose.positions[seg.b]];
          const err = Math.abs(distance(a, b) - seg.length);
          expect(err, `segment ${s}`).toBeLessThanOrEqual(lengthTolerance(seg.length, a, b, lengthFloor(problem)));
        });
      }),
      { seed: 20261213, numRuns: 400 },
    );
  });

  it('refine keeps every length of a tree exactly and is never worse than greedy', () => {
    fc.assert(
      fc.property(scene(false), ([skeleton, camera, targets]) => {
        const problem = makeProblem(skeleton, camera);
        const greedy = greedyFrame(problem, restFrame(problem), { targets });
        const refined = refineFrame(problem, { targets }, greedy);
        for (const p of refined.pose.positions) expect(p.every(Number.isFinite)).toBe(true);
        expect(refined.strained).toEqual([]);
        expect(refined.residualPx).toBeLessThanOrEqual(greedy.residualPx);
      }),
      { seed: 7, numRuns: 300 },
    );
  });

  it('refine resolves the strain greedy leaves in cycles, or reports it, and never yields NaN', () => {
    fc.assert(
      fc.property(scene(true), ([skeleton, camera, targets]) => {
        const problem = makeProblem(skeleton, camera);
        const greedy = greedyFrame(problem, restFrame(problem), { targets });
        const refined = refineFrame(problem, { targets }, greedy);
        for (const p of refined.pose.positions) expect(p.every(Number.isFinite)).toBe(true);
        expect(Number.isFinite(refined.residualPx)).toBe(true);
        if (greedy.strained.length === 0) expect(refined.residualPx).toBeLessThanOrEqual(greedy.residualPx);
        skeleton.segments.forEach((seg, s) => {
          const [a, b] = [refined.pose.positions[seg.a], refined.pose.positions[seg.b]];
          const ok = Math.abs(distance(a, b) - seg.length) <= lengthTolerance(seg.length, a, b, lengthFloor(problem));
          expect(ok || refined.strained.some((x) => x.segment === s), `segment ${s}`).toBe(true);
        });
      }),
      { seed: 99, numRuns: 300 },
    );
  });
});

import { describe, expect, it } from 'vitest';
import { distance } from '../math/vec3.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, trueFlips } from '../../test-support/mocapDrawings.ts';
import { makeProblem } from './problem.ts';
import { solveFrames, type FrameMode } from './solveSequence.ts';

// iClone rigs are not quite rigid: their links change length by up to 1.2e-7 between frames, and
// near the screen plane depth amplifies a length error e to sqrt(2 L e). They are held to 1e-3.
const tolerance = (family: string) => (family === 'iclone' ? 1e-3 : 1e-6);

describe('recovering real motion capture from its exact projection, true flips given', () => {
  for (const clip of listMocapClips()) {
    it(`recovers every joint of ${clip.file} from four views in greedy and refine`, () => {
      const truth = loadMocapTruth(clip, 30, 60);
      const height = truth.mapping.figureHeight;
      for (const { name, camera } of benchmarkCameras(truth)) {
        const problem = makeProblem(truth.skeleton, camera);
        const drawn = drawMocap(truth, camera, { kind: 'exact' });
        const flips = trueFlips(truth, camera);
        const frames = drawn.map((f, i) => ({ ...f, flips: flips[i] }));
        for (const mode of ['greedy', 'refine'] as FrameMode[]) {
          let worst = 0;
          solveFrames(problem, frames, mode, (sol, f) => {
            truth.frames[f].forEach((p, j) => (worst = Math.max(worst, distance(p, sol.pose.positions[j]))));
          });
          expect(worst / height, `${name} ${mode}`).toBeLessThan(tolerance(clip.family));
        }
      }
    });
  }
});

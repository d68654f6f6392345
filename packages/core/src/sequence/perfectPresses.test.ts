import { describe, expect, it } from 'vitest';
import { makeProblem } from '../solve/problem.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, mpjpe, pressGap, trueFlips } from '../../test-support/mocapDrawings.ts';
import { pressUntilRight } from '../../test-support/perfectUser.ts';
import { bipedPriors } from './posePriors.ts';
import { solveAuto, type AutoResult } from './solveAuto.ts';

// A short jog (41 frames at 30 fps), drawn exactly through the bench's orthographic camera: `auto`
// puts a few limbs on the wrong side there.
const clip = listMocapClips().find((c) => c.file.endsWith('cmu_02_03_run_jog_makehuman.bvh'))!;
const truth = loadMocapTruth(clip, 30, 400);
const { camera } = benchmarkCameras(truth).find((c) => c.name === 'orthographic')!;
const problem = makeProblem(truth.skeleton, camera);
const drawn = drawMocap(truth, camera, { kind: 'exact' });
const flips = trueFlips(truth, camera);
const gap = pressGap(truth);
const options = { fps: truth.fps, priors: bipedPriors(truth.skeleton, truth.mapping.bipedJoint), rigidGroups: truth.mapping.rigidGroups };

/** The (frame, segment) choices whose two solutions lie more than `gap` apart and that are wrong. */
const wrongChoices = (result: AutoResult) =>
  result.diagnostics.flatMap((d, t) => d.flips.filter((f) => f.rootGap > gap && result.frames[t].pose.flips[f.segment] !== flips[t][f.segment]).map((f) => `${f.segment}@${t}`));

describe('a perfect animator pressing flips (the accuracy bench\'s perfect presses)', () => {
  it('ends with every choice that matters right, pressing fewer frames than were wrong', () => {
    const before = wrongChoices(solveAuto(problem, drawn, options));
    expect(before.length).toBeGreaterThan(4);
    const { presses, result } = pressUntilRight(problem, drawn, flips, gap, truth.root, options);
    expect(wrongChoices(result)).toEqual([]);
    // A press fixes its frame and, re-solved, the frames around it: the run's other frames follow.
    expect(presses).toBeGreaterThan(0);
    expect(presses).toBeLessThan(before.length);
    expect(mpjpe(truth, result.frames.map((s) => s.pose.positions)) * (1.7 / truth.mapping.figureHeight)).toBeLessThan(0.001);
    // The presses are the animator's flips: the drawing handed in is left as it was.
    expect(drawn.every((f) => f.flips === undefined)).toBe(true);
  });

  it('flipping a limb over a whole wrong run at a time ends as right, in no more presses', () => {
    const single = pressUntilRight(problem, drawn, flips, gap, truth.root, options);
    const ranged = pressUntilRight(problem, drawn, flips, gap, truth.root, options, 'run');
    expect(wrongChoices(ranged.result)).toEqual([]);
    expect(ranged.presses).toBeGreaterThan(0);
    expect(ranged.presses).toBeLessThanOrEqual(single.presses);
    expect(mpjpe(truth, ranged.result.frames.map((s) => s.pose.positions)) * (1.7 / truth.mapping.figureHeight)).toBeLessThan(0.001);
  });
});

import { describe, expect, it } from 'vitest';
import { makeProblem } from '../solve/problem.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, type NoiseModel } from '../../test-support/mocapDrawings.ts';
import { drawnExactly } from './segmentTrack.ts';

const clips = ['cmu_02_01_walk_cc.bvh', 'cmu_02_03_run_jog_makehuman.bvh', 'salsa_01_partnerA.bvh'].map((name) => listMocapClips().find((c) => c.file.endsWith(name))!);

/** drawnExactly of each clip's drawing through each benchmark camera, at `fps` drawings a second. */
function verdicts(noise: NoiseModel, fps: number): boolean[] {
  let seed = 1;
  return clips.flatMap((clip) => {
    const truth = loadMocapTruth(clip, fps, 160);
    return benchmarkCameras(truth).map(({ camera }) => drawnExactly(makeProblem(truth.skeleton, camera), drawMocap(truth, camera, noise, seed++), fps));
  });
}

describe('drawnExactly', () => {
  it('reads exact drawings of real captures as exact, at 30 drawings a second and (all but a jog seen from the front) at 12', () => {
    expect(verdicts({ kind: 'exact' }, 30)).toEqual(new Array(12).fill(true));
    // At 12 a second the jog's true jerk, seen from the front, passes the floor: its limbs are
    // then judged one by one, as before the whole drawing was.
    expect(verdicts({ kind: 'exact' }, 12)).toEqual([true, true, true, true, true, true, false, true, true, true, true, true]);
  });

  it('reads drawings with 1% noise in their limbs\' lengths, and the hand model, as not exact', () => {
    expect(verdicts({ kind: 'white', lengthSigma: 0.01, jitterPx: 0.5 }, 30).some(Boolean)).toBe(false);
    expect(verdicts({ kind: 'white', lengthSigma: 0.01, jitterPx: 0.5 }, 12).some(Boolean)).toBe(false);
    expect(verdicts({ kind: 'hand', biasSigma: 0.04, driftSigma: 0.04, scaleSigma: 0.03, jitterPx: 1.5 }, 30).some(Boolean)).toBe(false);
  });
});

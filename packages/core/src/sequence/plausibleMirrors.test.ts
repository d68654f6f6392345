import { describe, expect, it } from 'vitest';
import { oppositeFlip } from '../skeleton/pose.ts';
import { makeProblem } from '../solve/problem.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth, mpjpe, trueFlips } from '../../test-support/mocapDrawings.ts';
import { mirrorCandidates } from './plausibleMirrors.ts';
import { bipedPriors, priorCost, priorSegment } from './posePriors.ts';
import { solveAuto } from './solveAuto.ts';
import { direction } from '../math/vec3.ts';

const clip = listMocapClips().find((c) => c.file.endsWith('cmu_02_01_walk_cc.bvh'))!;
const truth = loadMocapTruth(clip, 30, 400);
const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
const { camera } = benchmarkCameras(truth).find((c) => c.name === 'orthographic')!;
const problem = makeProblem(truth.skeleton, camera);
const frames = drawMocap(truth, camera, { kind: 'exact' }, 1);
const options = { fps: truth.fps, priors, rigidGroups: truth.mapping.rigidGroups };
const J = truth.mapping.bipedJoint;
const upperArm = truth.skeleton.segments.findIndex((s) => s.a === J.rightShoulder && s.b === J.rightElbow);
const mm = (positions: ReturnType<typeof solveAuto>['frames']) => (mpjpe(truth, positions.map((f) => f.pose.positions)) * 1700) / truth.mapping.figureHeight;

/** The priors on the right arm (the elbow's hinge), summed over the sequence. */
function armCost(result: ReturnType<typeof solveAuto>): number {
  let cost = 0;
  for (const prior of priors.filter((p) => p.kind === 'hinge' && p.upper === upperArm)) {
    const { a, b } = truth.skeleton.segments[priorSegment(prior)];
    for (const f of result.frames) cost += priorCost(truth.skeleton, prior, a, f.pose.positions, direction(f.pose.positions[a], f.pose.positions[b]));
  }
  return cost;
}

describe('preferPlausibleMirrors', () => {
  it('checks the limbs a hinge hangs from: the thighs and upper arms', () => {
    const names = mirrorCandidates(priors).map((s) => truth.skeleton.joints[truth.skeleton.segments[s].b].name);
    expect(names.sort()).toEqual(['CC_Base_L_Calf', 'CC_Base_L_Forearm', 'CC_Base_R_Calf', 'CC_Base_R_Forearm']);
  });

  it('turns back an upper arm taken as its mirror image: a real walk drawn exactly comes out within 1 mm, every arm state right', () => {
    const auto = solveAuto(problem, frames, options);
    expect(mm(auto.frames)).toBeLessThan(1);
    const flips = trueFlips(truth, camera);
    auto.frames.forEach((f, t) => auto.diagnostics[t].flips.some((d) => d.segment === upperArm && d.rootGap > 0.01) && expect(f.pose.flips[upperArm]).toBe(flips[t][upperArm]));
    // Its states stay automatic choices, with the confidence of the first solve.
    expect(auto.diagnostics.every((d) => d.flips.filter((f) => f.segment === upperArm).every((f) => f.automatic))).toBe(true);

    // The same arm pressed the other way in every frame: the animator's presses hold, the
    // elbow's hinge breaks, and the figure is centimetres off.
    const pressed = frames.map((f, t) => ({ ...f, flips: Object.assign([], { [upperArm]: oppositeFlip(auto.frames[t].pose.flips[upperArm]) }) }));
    const mirror = solveAuto(problem, pressed, options);
    mirror.frames.forEach((f, t) => expect(f.pose.flips[upperArm]).toBe(pressed[t].flips[upperArm]));
    expect(mm(mirror.frames)).toBeGreaterThan(10);
    expect(armCost(mirror)).toBeGreaterThan(2 * armCost(auto) + 1);
  });
});

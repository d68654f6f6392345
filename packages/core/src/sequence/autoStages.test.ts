import { describe, expect, it } from 'vitest';
import { makeProblem } from '../solve/problem.ts';
import { residualPx } from '../solve/frameDiagnostics.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { bipedPriors } from './posePriors.ts';
import { refineSequence } from './refineSequence.ts';
import { solveAuto } from './solveAuto.ts';

const truth = loadMocapTruth(listMocapClips()[0], 30, 200);
const priors = bipedPriors(truth.skeleton, truth.mapping.bipedJoint);
const { camera } = benchmarkCameras(truth)[1];
const problem = makeProblem(truth.skeleton, camera);

describe("solveAuto's optional stages", () => {
  it('refineSequence (on by default): the result is refineSequence applied to auto’s own result, which it keeps', () => {
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 4).slice(0, 100);
    const plain = solveAuto(problem, frames, { fps: 30, priors, refineSequence: false });
    const staged = solveAuto(problem, frames, { fps: 30, priors });
    expect(staged.frames).toEqual(refineSequence(problem, frames, plain.frames, { fps: 30 }).frames);
    expect(staged.frames).not.toEqual(plain.frames);
    expect(staged.unrefined).toEqual(plain.frames);
    expect(staged.diagnostics).toEqual(plain.diagnostics);
    expect(plain.unrefined).toBeUndefined();
  });

  it('refineSequence: re-solving a noisy drawing after a flip (reuse) ends where a full solve does', () => {
    const frames = drawMocap(truth, camera, { kind: 'white', lengthSigma: 0.05, jitterPx: 2 }, 4).slice(0, 100);
    const first = solveAuto(problem, frames, { fps: 30, priors });
    const names = (s: { a: number; b: number }) => [truth.skeleton.joints[s.a].name, truth.skeleton.joints[s.b].name].sort().join();
    const shin = truth.skeleton.segments.findIndex((s) => names(s) === 'LeftFoot,LeftLeg');
    const state = first.frames[40].pose.flips[shin] === 'toward' ? 'away' : 'toward';
    const flipped = frames.map((f, t) => (t === 40 ? { ...f, flips: Object.assign([], { [shin]: state }) } : f));
    const full = solveAuto(problem, flipped, { fps: 30, priors });
    const partial = solveAuto(problem, flipped, { fps: 30, priors, reuse: { result: first, segments: [shin] } });
    expect(partial.frames).toEqual(full.frames);
    expect(partial.diagnostics).toEqual(full.diagnostics);
    // Started from the refined frames instead, the re-solve would refine twice what it kept.
    const fromRefined = solveAuto(problem, flipped, { fps: 30, priors, reuse: { result: { ...first, unrefined: undefined }, segments: [shin] } });
    expect(fromRefined.frames).not.toEqual(full.frames);
  });

  it('drawingScale: an exact drawing solves exactly as without the stage, and says the scale was not applied', () => {
    const frames = drawMocap(truth, camera, { kind: 'exact' });
    const staged = solveAuto(problem, frames, { fps: 30, priors, drawingScale: true });
    expect(staged.drawingScale?.applied).toBe(false);
    expect(staged.frames).toEqual(solveAuto(problem, frames, { fps: 30, priors }).frames);
  });

  it('drawingScale: a drifting drawing is solved rescaled, with residuals reported against the drawing as drawn', () => {
    const long = loadMocapTruth(listMocapClips()[0], 30, 300);
    const side = benchmarkCameras(long)[0].camera;
    const problem = makeProblem(long.skeleton, side);
    const frames = drawMocap(long, side, { kind: 'exact', scaleWalk: 0.004 }, 1);
    const staged = solveAuto(problem, frames, { fps: 30, priors, drawingScale: true });
    expect(staged.drawingScale?.applied).toBe(true);
    staged.frames.forEach((f, t) => expect(f.residualPx).toBe(residualPx(problem.camera, f.pose.positions, frames[t].targets)));
    for (const f of staged.frames) {
      for (const s of truth.skeleton.segments) {
        const [a, b] = [f.pose.positions[s.a], f.pose.positions[s.b]];
        expect(Math.abs(Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) - s.length) / s.length).toBeLessThan(1e-9);
      }
    }
  });
});

import { describe, expect, it } from 'vitest';
import { projectPoint } from '../camera/camera.ts';
import type { PixelPoint } from '../math/vec3.ts';
import { makeProblem } from '../solve/problem.ts';
import { bipedPriorsByName } from '../sequence/posePriors.ts';
import { solveAuto } from '../sequence/solveAuto.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { benchmarkCameras, drawMocap, loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { fitProportions } from './fitProportions.ts';
import { bipedRigidGroups, bipedTemplate } from './templates.ts';

const template = bipedTemplate();
const byName = (name: string) => template.joints.findIndex((j) => j.name === name);

describe('fitProportions (limb lengths read off a drawn sequence)', () => {
  it('reads a real capture\'s proportions off its exact drawing, and the solve on them comes closer', () => {
    // The shared jump as the 19-point biped, drawn exactly from the front, nothing pinned.
    const truth = loadMocapTruth(listMocapClips().find((c) => c.file.endsWith('fairmotion/cmu_01_01_playground_forward_jumps.bvh'))!, 30, 400, { biped: true });
    const toTruth = template.joints.map((j) => truth.skeleton.joints.findIndex((q) => q.name === j.name));
    const { camera } = benchmarkCameras(truth).find((c) => c.name === 'front')!;
    const frames = drawMocap(truth, camera, { kind: 'exact' }).map((f) => ({ targets: toTruth.map((i) => f.targets[i]) }));
    const fit = fitProportions(template, frames.map((f) => f.targets))!;
    // Lengths as shares of the whole, against the capture's: measured 18.2% off on average for the template, 2.8% fitted.
    const shares = (lengths: number[]) => lengths.map((L) => L / lengths.reduce((a, b) => a + b, 0));
    const truthShares = shares(template.segments.map((s) => truth.skeleton.segments.find((q) => (q.a === toTruth[s.a] && q.b === toTruth[s.b]) || (q.a === toTruth[s.b] && q.b === toTruth[s.a]))!.length));
    const off = (lengths: number[]) => shares(lengths).reduce((sum, v, s) => sum + Math.abs(v / truthShares[s] - 1), 0) / lengths.length;
    expect(off(template.segments.map((s) => s.length))).toBeGreaterThan(0.15);
    expect(off(fit.skeleton.segments.map((s) => s.length))).toBeLessThan(0.04);
    // Bone directions solved on each, mean angle from the capture's: measured 24.6° → 10.2°.
    const angle = (skeleton: typeof template) => {
      const auto = solveAuto(makeProblem(skeleton, camera), frames, { fps: 30, priors: bipedPriorsByName(skeleton), rigidGroups: bipedRigidGroups(skeleton) });
      let sum = 0;
      auto.frames.forEach((f, t) =>
        skeleton.segments.forEach((s) => {
          const u = [0, 1, 2].map((i) => f.pose.positions[s.b][i] - f.pose.positions[s.a][i]);
          const v = [0, 1, 2].map((i) => truth.frames[t][toTruth[s.b]][i] - truth.frames[t][toTruth[s.a]][i]);
          sum += Math.acos(Math.min(1, (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / Math.hypot(...u) / Math.hypot(...v)));
        }),
      );
      return (sum / (frames.length * skeleton.segments.length) / Math.PI) * 180;
    };
    expect(angle(fit.skeleton)).toBeLessThan(angle(template) - 5);
  });

  it('gives a left and a right limb one length, keeps the overall size, each segment\'s rest direction and the feet on the floor', () => {
    // The template standing, drawn through a front camera with its left shin 20% long.
    const camera = { projection: 'orthographic' as const, position: [0, 1, 5] as [number, number, number], target: [0, 1, 0] as [number, number, number], up: [0, 1, 0] as [number, number, number], viewHeight: 2.5, width: 1000, height: 1000 };
    const problem = makeProblem(template, camera);
    const knee = byName('leftKnee'), ankle = byName('leftAnkle');
    const targets: (PixelPoint | undefined)[][] = Array.from({ length: 40 }, (_, t) =>
      template.joints.map((j, i) => {
        const p = [...j.rest];
        if (i === ankle) for (let k = 0; k < 3; k++) p[k] = template.joints[knee].rest[k] + (j.rest[k] - template.joints[knee].rest[k]) * 1.2;
        p[0] += 0.01 * Math.sin(t);
        return projectPoint(problem.camera, p as [number, number, number])!;
      }),
    );
    const fit = fitProportions(template, targets)!;
    const shin = (side: string) => fit.skeleton.segments.findIndex((s) => fit.skeleton.joints[s.a].name === `${side}Knee` && fit.skeleton.joints[s.b].name === `${side}Ankle`);
    expect(fit.factors[shin('left')]).toBeCloseTo(fit.factors[shin('right')], 12);
    const thigh = fit.skeleton.segments.findIndex((s) => fit.skeleton.joints[s.a].name === 'leftHip' && fit.skeleton.joints[s.b].name === 'leftKnee');
    expect(fit.factors[shin('left')] / fit.factors[thigh]).toBeCloseTo(1.1, 2);
    const sum = (sk: typeof template) => sk.segments.reduce((a, s) => a + s.length, 0);
    expect(sum(fit.skeleton)).toBeCloseTo(sum(template), 9);
    fit.skeleton.segments.forEach((s, i) => {
      const d = (sk: typeof template) => [0, 1, 2].map((k) => (sk.joints[s.b].rest[k] - sk.joints[s.a].rest[k]) / sk.segments[i].length);
      d(fit.skeleton).forEach((v, k) => expect(v).toBeCloseTo(d(template)[k], 9));
      expect(s.length / template.segments[i].length).toBeCloseTo(fit.factors[i], 9);
    });
    expect(Math.min(...fit.skeleton.joints.map((j) => j.rest[1]))).toBeCloseTo(Math.min(...template.joints.map((j) => j.rest[1])), 12);
  });

  it('says nothing about a sequence too short to read', () => {
    expect(fitProportions(template, Array.from({ length: 9 }, () => template.joints.map(() => [0, 0] as PixelPoint)))).toBeNull();
  });
});

import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { quatFromAxisAngle, quatRotate } from '../math/quat.ts';
import { add, distance, normalize, type WorldPoint } from '../math/vec3.ts';
import { rigidGroupsFromPoses } from './rigidGroups.ts';
import { makeSkeleton } from './skeleton.ts';

// A pelvis (hips with two hip points) and a free leg below one hip.
const figure = makeSkeleton({
  joints: [
    { name: 'hips', rest: [0, 1, 0] },
    { name: 'leftHip', rest: [0.1, 0.95, 0] },
    { name: 'rightHip', rest: [-0.1, 0.95, 0] },
    { name: 'knee', rest: [0.1, 0.5, 0] },
    { name: 'spine', rest: [0, 1.3, 0] },
  ],
  segments: [
    ['hips', 'leftHip'],
    ['hips', 'rightHip'],
    ['leftHip', 'knee'],
    ['hips', 'spine'],
  ],
});
const names = (groups: ReturnType<typeof rigidGroupsFromPoses>) =>
  groups.map((g) => `${figure.joints[g.joint].name}: ${g.segments.map((s) => `${figure.joints[figure.segments[s].a].name}>${figure.joints[figure.segments[s].b].name}`).join(' ')}`);

describe('rigidGroupsFromPoses', () => {
  it('finds the pelvis that turns as one body, and not the leg or spine that bend on their own (seeded)', () => {
    fc.assert(
      fc.property(
        fc.array(fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true })), { minLength: 3, maxLength: 8 }),
        (turns) => {
          const poses = turns.map(([a, b, c]): WorldPoint[] => {
            const pelvis = quatFromAxisAngle(normalize([1, a, 0.3]), b);
            const at = (p: WorldPoint) => add([0, 1, 0], quatRotate(pelvis, [p[0], p[1] - 1, p[2]]));
            const leftHip = at([0.1, 0.95, 0]);
            const leg = quatFromAxisAngle([1, 0, 0], c);
            return [[0, 1, 0], leftHip, at([-0.1, 0.95, 0]), add(leftHip, quatRotate(leg, [0, -0.45, 0])), add([0, 1, 0], quatRotate(quatFromAxisAngle([0, 0, 1], c * a), [0, 0.3, 0]))];
          });
          // The leg and spine must really move relative to the pelvis for the test to mean anything.
          fc.pre(poses.some((p) => Math.abs(distance(p[3], p[2]) - distance(figure.joints[3].rest, figure.joints[2].rest)) > 1e-3));
          fc.pre(poses.some((p) => Math.abs(distance(p[4], p[1]) - distance(figure.joints[4].rest, figure.joints[1].rest)) > 1e-3));
          expect(names(rigidGroupsFromPoses(figure, poses))).toEqual(['hips: hips>leftHip hips>rightHip']);
        },
      ),
      { seed: 7, numRuns: 60 },
    );
  });

  it('calls every pair rigid in the rest pose alone, and drops the pairs of a point that moves past the tolerance', () => {
    const rest = figure.joints.map((j) => j.rest);
    expect(names(rigidGroupsFromPoses(figure, [rest]))).toEqual(['hips: hips>leftHip hips>rightHip hips>spine', 'leftHip: hips>leftHip leftHip>knee']);
    const stretched = rest.map((p, j): WorldPoint => (j === 2 ? [p[0] - 1e-3, p[1], p[2]] : p));
    expect(names(rigidGroupsFromPoses(figure, [rest, stretched], 1e-4))).toEqual(['hips: hips>leftHip hips>spine', 'leftHip: hips>leftHip leftHip>knee']);
    expect(names(rigidGroupsFromPoses(figure, [rest, stretched], 1e-2))).toEqual(names(rigidGroupsFromPoses(figure, [rest])));
  });

  it('reads the hands and the pelvis of a real capture as rigid bodies', () => {
    const clip = listMocapClips().find((c) => c.file.includes('salsa'))!;
    const truth = loadMocapTruth(clip, 30, 60);
    const n = (j: number) => truth.skeleton.joints[j].name;
    const groups = new Map(truth.mapping.rigidGroups.map((g) => [n(g.joint), g.segments.map((s) => n(truth.skeleton.segments[s].a === g.joint ? truth.skeleton.segments[s].b : truth.skeleton.segments[s].a)).sort()]));
    expect(groups.get('hip')).toEqual(['abdomen', 'lButtock', 'rButtock']);
    expect(groups.get('rHand')).toEqual(['rIndex1', 'rMid1', 'rPinky1', 'rRing1', 'rThumb1']);
    // The shoulder turns on its own: the upper arm is not rigid with the collar bone's parent.
    expect(groups.get('rShldr')).toBeUndefined();
  });
});

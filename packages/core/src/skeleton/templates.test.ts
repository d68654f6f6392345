import { describe, expect, it } from 'vitest';
import { skeletonProblems } from '../document/sceneProblems.ts';
import { skeletonToDocument } from '../document/documentSkeleton.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS } from '../formats/bvh/bipedJoints.ts';
import { distance } from '../math/vec3.ts';
import { mirroredName } from '../document/skeletonEdits.ts';
import { mirrorPoint } from './mirror.ts';
import { skeletonTopology } from './skeleton.ts';
import { listMocapClips } from '../../test-support/mocapClips.ts';
import { loadMocapTruth } from '../../test-support/mocapDrawings.ts';
import { bipedRigidGroups, bipedTemplate, SKELETON_TEMPLATES } from './templates.ts';

describe('skeleton templates', () => {
  it('are each one connected, valid skeleton with every point above the floor', () => {
    expect(SKELETON_TEMPLATES.map((t) => t.id)).toEqual(['biped', 'quadruped', 'lamp']);
    for (const t of SKELETON_TEMPLATES) {
      const s = t.build();
      expect(skeletonProblems(skeletonToDocument(s)), t.id).toEqual([]);
      expect(skeletonTopology(s).partCount, t.id).toBe(1);
      expect(Math.min(...s.joints.map((j) => j.rest[1])), t.id).toBeGreaterThanOrEqual(0);
      for (const seg of s.segments) expect(seg.length, t.id).toBeGreaterThan(0.04);
    }
  });

  it('build the human biped from the canonical mocap joint set, about 1.7 m tall', () => {
    const s = bipedTemplate();
    expect(s.joints.map((j) => j.name)).toEqual([...BIPED_JOINTS]);
    expect(s.segments.map((seg) => [s.joints[seg.a].name, s.joints[seg.b].name])).toEqual(BIPED_SEGMENTS.map(([a, b]) => [a, b]));
    const head = s.joints.find((j) => j.name === 'head')!.rest[1];
    // The head point is the skull base; the crown is about 0.14 m higher.
    expect(head + 0.14).toBeGreaterThan(1.65);
    expect(head + 0.14).toBeLessThan(1.75);
    const feet = ['leftToe', 'rightToe'].map((n) => s.joints.find((j) => j.name === n)!.rest[1]);
    for (const y of feet) expect(y).toBeLessThan(0.05);
  });

  it('make the biped left-right symmetric across its midline (x = 0)', () => {
    const s = bipedTemplate();
    const at = new Map(s.joints.map((j) => [j.name, j.rest]));
    for (const j of s.joints) {
      const other = at.get(mirroredName(j.name) ?? j.name)!;
      expect(distance(mirrorPoint({ point: [0, 0, 0], normal: [1, 0, 0] }, j.rest), other), j.name).toBeLessThan(1e-12);
    }
    // The figure's left is at +x: it faces +z, toward the default camera.
    expect(at.get('leftShoulder')![0]).toBeGreaterThan(0);
  });

  it('give the biped its pelvis as one rigid body, as the shared captures have it', () => {
    const s = bipedTemplate();
    const named = (g: { joint: number; segments: number[] }) => ({ joint: s.joints[g.joint].name, segments: g.segments.map((k) => [s.joints[s.segments[k].a].name, s.joints[s.segments[k].b].name]) });
    expect(bipedRigidGroups(s).map(named)).toEqual([{ joint: 'hips', segments: [['hips', 'leftHip'], ['hips', 'rightHip']] }]);
    expect(SKELETON_TEMPLATES.find((t) => t.id === 'biped')!.rigidGroups).toBe(bipedRigidGroups);
    // The clips as the biped: every capture's own rigid bodies but one hold both hip segments in
    // one. The exception is a rig whose hip points move against each other (by 5.6%).
    const without = listMocapClips().filter((clip) => {
      const truth = loadMocapTruth(clip, 30, 400, { biped: true });
      const hip = (side: string) => truth.skeleton.segments.findIndex((seg) => truth.skeleton.joints[seg.b].name === side && truth.skeleton.joints[seg.a].name === 'hips');
      return !truth.mapping.rigidGroups.some((g) => g.segments.includes(hip('leftHip')) && g.segments.includes(hip('rightHip')));
    });
    expect(without.map((c) => c.file)).toEqual(['TMoCo__InverseKinematics/cmu_02_01_walk.bvh']);
    // A skeleton without the biped's hips has none.
    expect(bipedRigidGroups(SKELETON_TEMPLATES.find((t) => t.id === 'lamp')!.build())).toEqual([]);
  });
});

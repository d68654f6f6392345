import { describe, expect, it } from 'vitest';
import { skeletonProblems } from '../document/sceneProblems.ts';
import { skeletonToDocument } from '../document/documentSkeleton.ts';
import { BIPED_JOINTS, BIPED_SEGMENTS } from '../formats/bvh/bipedJoints.ts';
import { distance } from '../math/vec3.ts';
import { mirroredName } from '../document/skeletonEdits.ts';
import { mirrorPoint } from './mirror.ts';
import { skeletonTopology } from './skeleton.ts';
import { bipedTemplate, SKELETON_TEMPLATES } from './templates.ts';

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
});

import { describe, expect, it } from 'vitest';
import { distance, type Vec3 } from '../math/vec3.ts';
import { documentSkeleton } from './documentSkeleton.ts';
import { posePositions } from './posePositions.ts';
import type { DocumentSkeleton } from './schema.ts';

/** A leg (hip, knee, foot), a toe added to the foot, and a prop standing on its own. */
const skeleton: DocumentSkeleton = {
  points: [
    { id: 'hip', name: 'hip', rest: [0, 1, 0], lock: null },
    { id: 'knee', name: 'knee', rest: [0, 0.5, 0.1], lock: null },
    { id: 'foot', name: 'foot', rest: [0, 0, 0], lock: null },
    { id: 'toe', name: 'toe', rest: [0, 0, 0.2], lock: null },
    { id: 'tip', name: 'tip', rest: [0, 0, 0.3], lock: null },
    { id: 'prop', name: 'prop', rest: [2, 0, 0], lock: null },
  ],
  segments: [
    { id: 's1', a: 'hip', b: 'knee' },
    { id: 's2', a: 'knee', b: 'foot' },
    { id: 's3', a: 'foot', b: 'toe' },
    { id: 's4', a: 'toe', b: 'tip' },
  ],
};
const view = documentSkeleton(skeleton);

describe('a stored pose\'s positions for the skeleton as it is now', () => {
  it('are the stored ones where the pose has every point', () => {
    const stored: Record<string, Vec3> = { hip: [1, 1, 1], knee: [1, 0.5, 1.1], foot: [1, 0, 1], toe: [1.2, 0, 1], tip: [1.3, 0, 1], prop: [5, 5, 5] };
    expect(posePositions(view, stored)).toEqual(Object.values(stored));
  });

  it('hang points added since from the nearest posed one at their rest offsets, so their segments keep their lengths', () => {
    // Posed before the toe and its tip existed: the leg moved 1 m along x and z.
    const p = posePositions(view, { hip: [1, 1, 1], knee: [1, 0.5, 1.1], foot: [1, 0, 1], prop: [2, 0, 0], gone: [9, 9, 9] })!;
    expect(p[3]).toEqual([1, 0, 1.2]);
    expect(p[4]).toEqual([1, 0, 1.3]);
    for (const s of view.skeleton.segments) expect(distance(p[s.a], p[s.b])).toBeCloseTo(s.length, 12);
  });

  it('leave a new part with nothing posed in reach where it was built, and are none for a pose of no point of the skeleton', () => {
    const p = posePositions(view, { hip: [1, 1, 1], knee: [1, 0.5, 1.1], foot: [1, 0, 1], toe: [1.2, 0, 1], tip: [1.3, 0, 1] })!;
    expect(p[5]).toEqual([2, 0, 0]);
    expect(posePositions(view, {})).toBeNull();
    expect(posePositions(view, { gone: [0, 0, 0] })).toBeNull();
  });
});

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { documentSkeleton, skeletonToDocument } from './documentSkeleton.ts';
import { parseDocument } from './loadDocument.ts';

const v3 = () => {
  const r = parseDocument(readFileSync(new URL('./fixtures/v3.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
};

describe('the document skeleton as a core skeleton', () => {
  it('converts points, locks and segments with rest lengths, and maps ids both ways', () => {
    const view = documentSkeleton(v3().scene.skeleton);
    expect(view.skeleton.joints).toEqual([
      { name: 'hip', rest: [0, 1, 0] },
      { name: 'knee', rest: [0, 0.5, 0.1] },
      { name: 'foot', rest: [0, 0, 0], lock: { point: [0, 0, 0], normal: [0, 1, 0] } },
    ]);
    expect(view.skeleton.segments.map((s) => [s.a, s.b])).toEqual([[0, 1], [1, 2]]);
    expect(view.skeleton.segments[0].length).toBeCloseTo(Math.hypot(0.5, 0.1), 15);
    expect(view.pointIds).toEqual(['p1', 'p2', 'p3']);
    expect(view.segmentIds).toEqual(['s1', 's2']);
    expect(view.jointOf.get('p3')).toBe(2);
    expect(view.segmentOf.get('s2')).toBe(1);
  });

  it('gives the same skeleton makeSkeleton builds from the same names', () => {
    const view = documentSkeleton(v3().scene.skeleton);
    const made = makeSkeleton({ joints: view.skeleton.joints, segments: [['hip', 'knee'], ['knee', 'foot']] });
    expect(view.skeleton).toEqual(made);
  });

  it('round-trips a core skeleton through the document form', () => {
    const core = documentSkeleton(v3().scene.skeleton).skeleton;
    const doc = skeletonToDocument(core, 'bvh-');
    expect(doc.points.map((p) => p.id)).toEqual(['bvh-p0', 'bvh-p1', 'bvh-p2']);
    expect(doc.segments).toEqual([{ id: 'bvh-s0', a: 'bvh-p0', b: 'bvh-p1' }, { id: 'bvh-s1', a: 'bvh-p1', b: 'bvh-p2' }]);
    expect(documentSkeleton(doc).skeleton).toEqual(core);
  });

  it('throws on a segment naming an unknown point, which validation never lets through', () => {
    expect(() => documentSkeleton({ points: [], segments: [{ id: 's', a: 'x', b: 'y' }] })).toThrow('documentSkeleton: segment names unknown point id "x"');
  });
});

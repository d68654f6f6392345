import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { makeSkeleton } from '../skeleton/skeleton.ts';
import { documentSkeleton, segmentByEnds, skeletonToDocument } from './documentSkeleton.ts';
import { parseDocument } from './loadDocument.ts';
import type { ProjectDocument } from './schema.ts';
import { serializeDocument } from './serializeDocument.ts';
import { addSegment, deletePoints, deleteSegments, renamePoint, type SkeletonEditResult } from './skeletonEdits.ts';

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

  it('finds a segment by its two end points in either order, and none between points it does not join', () => {
    const find = segmentByEnds(v3().scene.skeleton);
    expect([find('p1', 'p2'), find('p2', 'p1'), find('p3', 'p2')]).toEqual([0, 0, 1]);
    expect([find('p1', 'p3'), find('p1', 'p1'), find('p1', 'nowhere')]).toEqual([undefined, undefined, undefined]);
    // Ids are free text: a pair of ids is not confused with another pair that reads the same run together.
    const spaced = segmentByEnds({ points: [], segments: [{ id: 's', a: 'a b', b: 'c' }] });
    expect([spaced('a b', 'c'), spaced('a', 'b c')]).toEqual([0, undefined]);
  });

  it('throws on a segment naming an unknown point, which validation never lets through', () => {
    expect(() => documentSkeleton({ points: [], segments: [{ id: 's', a: 'x', b: 'y' }] })).toThrow('documentSkeleton: segment names unknown point id "x"');
  });
});

describe('the document skeleton\'s rigid groups', () => {
  const v6 = () => {
    const r = parseDocument(readFileSync(new URL('./fixtures/v6.flipbook3d', import.meta.url), 'utf8'));
    if (!r.ok) throw new Error(r.error.message);
    return r.document;
  };
  const edited = (r: SkeletonEditResult) => {
    if (!r.ok) throw new Error(r.message);
    // Saved and opened again, as a user would: the edited file must still load.
    const again = parseDocument(serializeDocument(r.document));
    if (!again.ok) throw new Error(again.error.message);
    return again.document;
  };
  const groupsOf = (doc: ProjectDocument) => documentSkeleton(doc.scene.skeleton).rigidGroups;

  it('resolve to joint and segment indices, a segment found by its end points in either order', () => {
    // Points c n l r e are joints 0-4; segments sn sl sr(r-c) se are 0-3.
    expect(groupsOf(v6())).toEqual([{ joint: 0, segments: [0, 1, 2] }]);
  });

  it('are none for a skeleton that stores none', () => {
    expect(documentSkeleton(v3().scene.skeleton).rigidGroups).toEqual([]);
  });

  it('drop a segment deleted by a skeleton edit, then the whole group once fewer than two are left, without failing to load', () => {
    const one = edited(deleteSegments(v6(), new Set(['sl'])));
    expect(groupsOf(one)).toEqual([{ joint: 0, segments: [0, 1] }]);
    const two = edited(deleteSegments(one, new Set(['sn'])));
    expect(groupsOf(two)).toEqual([]);
    expect(documentSkeleton(two.scene.skeleton).skeleton.segments).toHaveLength(2);
  });

  it('drop the segments of a deleted point, and the group of a deleted joint', () => {
    const shoulder = edited(deletePoints(v6(), new Set(['r'])));
    expect(groupsOf(shoulder)).toEqual([{ joint: 0, segments: [0, 1] }]);
    expect(groupsOf(edited(deletePoints(v6(), new Set(['c']))))).toEqual([]);
  });

  it('keep a segment deleted and drawn again between the same points, and survive renaming a point', () => {
    const gone = edited(deleteSegments(v6(), new Set(['sn'])));
    const back = edited(addSegment(gone, { id: 'sn2', a: 'n', b: 'c' }));
    expect(groupsOf(back)).toEqual([{ joint: 0, segments: [3, 0, 1] }]);
    expect(groupsOf(edited(renamePoint(v6(), 'c', 'upper chest')))).toEqual(groupsOf(v6()));
  });

  it('ignore a segment that does not touch the group\'s joint, or is listed twice', () => {
    const doc = v6();
    doc.scene.skeleton.rigidGroups = [{ joint: 'c', segments: [['c', 'n'], ['n', 'c'], ['l', 'e']] }];
    expect(groupsOf(doc)).toEqual([]);
  });

  it('round-trip core rigid groups through the document form', () => {
    const view = documentSkeleton(v6().scene.skeleton);
    const doc = skeletonToDocument(view.skeleton, 'x-', view.rigidGroups);
    expect(doc.rigidGroups).toEqual([{ joint: 'x-p0', segments: [['x-p0', 'x-p1'], ['x-p0', 'x-p2'], ['x-p0', 'x-p3']] }]);
    expect(documentSkeleton(doc).rigidGroups).toEqual(view.rigidGroups);
    expect(skeletonToDocument(view.skeleton)).not.toHaveProperty('rigidGroups');
  });
});

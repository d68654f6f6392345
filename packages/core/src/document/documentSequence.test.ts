import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { documentSequence, posedDrawings } from './documentSequence.ts';
import { documentSkeleton } from './documentSkeleton.ts';
import { loadDocument } from './loadDocument.ts';

const demo = () => {
  const loaded = loadDocument(JSON.parse(readFileSync(new URL('../../../../examples/jump.flipbook3d', import.meta.url), 'utf8')));
  if (!loaded.ok) throw new Error(loaded.error.message);
  return loaded.document;
};

describe('documentSequence (the posed drawings as the sequence solve sees them)', () => {
  it('times the demo flipbook, drawn on twos at 24 fps, at 12 drawings a second', () => {
    const doc = demo();
    expect(doc.scene.fps).toBe(24);
    expect(doc.frames.every((f) => f.hold === 2)).toBe(true);
    const seq = documentSequence(doc, documentSkeleton(doc.scene.skeleton));
    expect(seq.indices).toEqual(doc.frames.map((_, i) => i));
    expect(seq.fps).toBe(12);
  });

  it('leaves out a drawing without targets but keeps its time: the rate is of the drawings solved, over the span they cover', () => {
    const doc = demo();
    const skipped = doc.frames[3].id;
    const poses = { ...doc.scene.poses, [skipped]: { ...doc.scene.poses[skipped], targets: {} } };
    const held = doc.frames.map((f, i) => (i === 0 ? { ...f, hold: 6 } : f));
    const seq = documentSequence({ ...doc, frames: held, scene: { ...doc.scene, poses } }, documentSkeleton(doc.scene.skeleton));
    const n = doc.frames.length;
    expect(seq.indices).not.toContain(3);
    expect(posedDrawings({ ...doc, scene: { ...doc.scene, poses } })).toEqual(seq.indices);
    expect(posedDrawings({ ...doc, scene: { ...doc.scene, poses } }, 2, 4)).toEqual([2, 4]);
    expect(seq.frames).toHaveLength(n - 1);
    // n - 1 drawings over 6 + 2 (n - 1) screen frames, the last one's hold among them.
    expect(seq.fps).toBeCloseTo((24 * (n - 1)) / (6 + 2 * (n - 1)), 12);
  });

  it('gives a lone posed drawing the rate of its hold, and a range with none the scene rate', () => {
    const doc = demo();
    const seq = documentSequence(doc, documentSkeleton(doc.scene.skeleton), 5, 5);
    expect(seq.indices).toEqual([5]);
    expect(seq.fps).toBe(12);
    const unposed = { ...doc, scene: { ...doc.scene, poses: {} } };
    expect(documentSequence(unposed, documentSkeleton(doc.scene.skeleton)).fps).toBe(24);
  });

  it('counts the last drawing\'s hold like the others: held longer at the end or at the start, the rate is the same', () => {
    const doc = demo();
    const n = doc.frames.length;
    const at = (i: number) => documentSequence({ ...doc, frames: doc.frames.map((f, k) => (k === i ? { ...f, hold: 12 } : f)) }, documentSkeleton(doc.scene.skeleton)).fps;
    expect(at(0)).toBe((24 * n) / (12 + 2 * (n - 1)));
    expect(at(n - 1)).toBe(at(0));
  });
});

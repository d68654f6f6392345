import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { addStroke, deleteFrame, duplicateFrame, insertFrame, moveFrame, removeStrokes, setHold, setLayerSettings } from './edits.ts';
import { parseDocument } from './loadDocument.ts';
import { emptyFrame, newDocument } from './newDocument.ts';
import { serializeDocument } from './serializeDocument.ts';
import type { ProjectDocument, Stroke } from './schema.ts';
import { MAX_MOTION_FRAMES } from './sceneMotion.ts';
import { drawingAtTime, drawingStart, longestHold, screenLength } from './timeline.ts';

const stroke = (id: string): Stroke => ({ id, color: '#000000', size: 4, points: [[0, 0, 0.5, 0]] });

function threeFrames(): ProjectDocument {
  let doc = newDocument('a');
  doc = insertFrame(doc, 1, emptyFrame('b'));
  doc = insertFrame(doc, 2, emptyFrame('c'));
  return doc;
}

describe('document edits', () => {
  it('add a stroke without touching the old document or other frames', () => {
    const before = threeFrames();
    const after = addStroke(before, 1, 'rough', stroke('s'));
    expect(before.frames[1].layers.rough.strokes).toEqual([]);
    expect(after.frames[1].layers.rough.strokes.map((s) => s.id)).toEqual(['s']);
    expect(after.frames[0]).toBe(before.frames[0]);
    expect(after.frames[1].layers.clean).toBe(before.frames[1].layers.clean);
  });

  it('remove strokes by id from both cels, and return the same document when nothing matched', () => {
    let doc = addStroke(threeFrames(), 0, 'rough', stroke('r'));
    doc = addStroke(doc, 0, 'clean', stroke('c'));
    doc = addStroke(doc, 0, 'clean', stroke('k'));
    const after = removeStrokes(doc, 0, new Set(['r', 'c']));
    expect(after.frames[0].layers.rough.strokes).toEqual([]);
    expect(after.frames[0].layers.clean.strokes.map((s) => s.id)).toEqual(['k']);
    expect(removeStrokes(doc, 0, new Set(['nope']))).toBe(doc);
  });

  it('duplicate a frame right after itself, sharing its drawing', () => {
    const doc = setHold(addStroke(threeFrames(), 0, 'rough', stroke('s')), 0, 2);
    const after = duplicateFrame(doc, 0, 'a2');
    expect(after.frames.map((f) => f.id)).toEqual(['a', 'a2', 'b', 'c']);
    expect(after.frames[1].hold).toBe(2);
    expect(after.frames[1].layers).toBe(doc.frames[0].layers);
  });

  it('delete a posed frame with its pose, so the project still loads, and duplicate a posed frame with its pose', () => {
    const pose = { targets: {}, pins: {}, flips: {}, key: true, positions: {}, easeIn: 0.5, easeOut: 0, hold: false };
    const doc: ProjectDocument = { ...threeFrames(), scene: { ...threeFrames().scene, poses: { b: pose } } };
    const gone = deleteFrame(doc, 1);
    expect(gone.scene.poses).toEqual({});
    expect(parseDocument(serializeDocument(gone)).ok).toBe(true);
    expect(deleteFrame(doc, 0).scene.poses).toBe(doc.scene.poses);
    const copy = duplicateFrame(doc, 1, 'b2');
    expect(copy.scene.poses).toEqual({ b: pose, b2: pose });
    expect(duplicateFrame(doc, 0, 'a2').scene.poses).toBe(doc.scene.poses);
  });

  it('keep the last frame when asked to delete it', () => {
    const one = newDocument('a');
    expect(deleteFrame(one, 0)).toBe(one);
    expect(deleteFrame(threeFrames(), 1).frames.map((f) => f.id)).toEqual(['a', 'c']);
  });

  it('refuse a duplicate frame id, out-of-range indices and a zero hold', () => {
    expect(() => insertFrame(threeFrames(), 0, emptyFrame('b'))).toThrow(/already used/);
    expect(() => moveFrame(threeFrames(), 0, 3)).toThrow(/outside 0..2/);
    expect(() => setHold(threeFrames(), 0, 0)).toThrow(/at least 1/);
  });

  it('lock a layer without changing the other', () => {
    const doc = setLayerSettings(threeFrames(), 'clean', { locked: true });
    expect(doc.layerSettings).toEqual({ rough: { visible: true, locked: false }, clean: { visible: true, locked: true } });
  });

  it('move frames as a permutation: the same frames, the moved one at its new place', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 12 }), fc.nat(), fc.nat(), (n, a, b) => {
        let doc = newDocument('f0');
        for (let i = 1; i < n; i++) doc = insertFrame(doc, i, emptyFrame(`f${i}`));
        const from = a % n;
        const to = b % n;
        const after = moveFrame(doc, from, to);
        expect(after.frames[to].id).toBe(`f${from}`);
        expect(after.frames.map((f) => f.id).sort()).toEqual(doc.frames.map((f) => f.id).sort());
      }),
      { seed: 4242, numRuns: 200 },
    );
  });
});

describe('timeline with exposure', () => {
  it('holds drawings on twos: 3 drawings of hold 2, 1, 3 run 6 screen frames', () => {
    let doc = threeFrames();
    doc = setHold(setHold(doc, 0, 2), 2, 3);
    expect(screenLength(doc)).toBe(6);
    expect([0, 1, 2, 3, 4, 5, 6, -1].map((t) => drawingAtTime(doc, t))).toEqual([0, 0, 1, 2, 2, 2, 2, 0]);
    expect([0, 1, 2].map((i) => drawingStart(doc, i))).toEqual([0, 2, 3]);
  });

  it('gives a drawing the longest hold that keeps the project within what an export can hold, and no more', () => {
    const doc = setHold(setHold(threeFrames(), 0, 2), 2, 3);
    expect(longestHold(doc, 2)).toBe(MAX_MOTION_FRAMES - 3);
    expect(screenLength(setHold(doc, 2, longestHold(doc, 2)))).toBe(1_000_000);
  });

  it('shows drawing i at its own start time, for any holds', () => {
    fc.assert(
      fc.property(fc.array(fc.integer({ min: 1, max: 6 }), { minLength: 1, maxLength: 20 }), (holds) => {
        let doc = newDocument('f0');
        holds.forEach((h, i) => {
          if (i > 0) doc = insertFrame(doc, i, emptyFrame(`f${i}`));
          doc = setHold(doc, i, h);
        });
        holds.forEach((_, i) => expect(drawingAtTime(doc, drawingStart(doc, i))).toBe(i));
        expect(screenLength(doc)).toBe(holds.reduce((a, b) => a + b, 0));
      }),
      { seed: 7, numRuns: 200 },
    );
  });
});

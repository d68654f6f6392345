import { describe, expect, it } from 'vitest';
import { liftSpecOutputText } from '../../../test-support/liftSpecExample.ts';
import { makeSkeleton } from '../../skeleton/skeleton.ts';
import { parsePose3d, pose3dFrames } from './parsePose3d.ts';

const skeleton = makeSkeleton({
  joints: [
    { name: 'hips', rest: [0, 1, 0] },
    { name: 'knee', rest: [0, 0.55, 0.05] },
    { name: 'ankle', rest: [0, 0.1, 0] },
  ],
  segments: [
    ['hips', 'knee'],
    ['knee', 'ankle'],
  ],
});

describe('parsePose3d', () => {
  it("reads the spec's own output example", () => {
    const r = parsePose3d(liftSpecOutputText());
    if (!r.ok) throw new Error(r.error);
    const frames = pose3dFrames(r.value, skeleton);
    if (!frames.ok) throw new Error(frames.error);
    expect(frames.value).toEqual([
      { pose: { positions: [[0, 1, 0], [0.01, 0.55, 0.05], [0, 0.1, 0]], flips: ['away', 'toward'] }, residualPx: 0, strained: [] },
    ]);
  });

  it('names the field of a shape error', () => {
    const doc = JSON.parse(liftSpecOutputText());
    doc.frames[0].joints.knee = [1, 2];
    expect(parsePose3d(JSON.stringify(doc))).toEqual({ ok: false, error: 'frames[0].joints.knee: expected [x, y, z], got an array of 2' });
    doc.frames[0].joints.knee = [1, 2, 3];
    doc.frames[0].residualPx = -1;
    expect(parsePose3d(JSON.stringify(doc))).toEqual({ ok: false, error: 'frames[0].residualPx: expected a number >= 0, got -1' });
  });

  it('refuses frames that do not match the skeleton', () => {
    const doc = JSON.parse(liftSpecOutputText());
    delete doc.frames[0].joints.ankle;
    const r = parsePose3d(JSON.stringify(doc));
    expect(r.ok && pose3dFrames(r.value, skeleton)).toEqual({ ok: false, error: "frames[0].joints: expected exactly the skeleton's 3 joints" });
    const doc2 = JSON.parse(liftSpecOutputText());
    doc2.frames[0].flips = { 'hips>knee': 'away', 'ankle>knee': 'toward' };
    const r2 = parsePose3d(JSON.stringify(doc2));
    expect(r2.ok && pose3dFrames(r2.value, skeleton)).toEqual({
      ok: false,
      error: 'frames[0].flips: expected one flip per segment, keyed "a>b" as the skeleton declares it',
    });
  });
});

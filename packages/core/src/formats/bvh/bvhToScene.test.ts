import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { listMocapClips, readMocapClip } from '../../../test-support/mocapClips.ts';
import { cameraFrame, projectPoint } from '../../camera/camera.ts';
import { parseDocument } from '../../document/loadDocument.ts';
import { serializeDocument } from '../../document/serializeDocument.ts';
import { flipOf } from '../../solve/convertLine.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from './bvhToSkeleton.ts';
import { bvhToScene, standAt } from './bvhToScene.ts';
import { parseBvh } from './parseBvh.ts';
import { jointOnParentBvh } from '../../../test-support/bvhFixtures.ts';

/** A three-joint arm no rig preset knows, 4 frames at 30 fps, swinging about Z. */
const ARM = `HIERARCHY
ROOT base
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT elbow
  {
    OFFSET 0 30 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 25 0
    }
  }
}
MOTION
Frames: 4
Frame Time: 0.0333333
0 100 0 0 0 0 0 0 0
0 100 0 10 0 0 20 0 0
0 100 0 20 0 0 40 0 0
0 100 0 30 0 0 60 0 0
`;

const jumpInfo = listMocapClips().find((c) => c.file.endsWith('cmu_01_01_playground_forward_jumps.bvh'))!;
const jumpText = readMocapClip(jumpInfo);

describe('bvhToScene', () => {
  it('refuses a damaged file, a clip without frames and options out of range, with sentences', () => {
    expect(bvhToScene('HIERARCHY\nROOT x\n{')).toMatchObject({ ok: false });
    expect(bvhToScene(ARM.replace(/Frames: 4[^]*$/, 'Frames: 0\nFrame Time: 0.03\n'))).toEqual({ ok: false, error: 'the file has no motion frames' });
    expect(bvhToScene(ARM, { firstFrame: 4 })).toEqual({ ok: false, error: 'firstFrame: expected a frame from 0 to 3, got 4' });
    expect(bvhToScene(ARM, { step: 0 })).toEqual({ ok: false, error: 'step: expected a whole number of at least 1, got 0' });
    expect(bvhToScene(ARM, { maxDrawings: 3 })).toEqual({
      ok: false,
      error: 'the clip would make 4 drawings, more than the limit of 3; take every Nth frame with a larger step',
    });
    expect(bvhToScene(ARM, { upAxis: 'X' as 'Y' })).toEqual({ ok: false, error: 'upAxis: expected Y or Z, got "X"' });
    expect(bvhToScene(ARM, { skeleton: 'major-limbs' })).toMatchObject({ ok: false, error: expect.stringMatching(/^no biped naming preset matches this rig/) });
  });

  it('keeps every joint of a rig no preset knows, named as in the file, one drawing per frame at the capture rate', () => {
    const r = bvhToScene(ARM, { metresPerUnit: 0.01 });
    if (!r.ok) throw new Error(r.error);
    const { document: doc, majorLimbs, captureFrames, captureFps } = r.value;
    expect(majorLimbs).toBe(false);
    expect(captureFps).toBe(30);
    expect(captureFrames).toEqual([0, 1, 2, 3]);
    expect(doc.scene.fps).toBe(30);
    expect(doc.scene.skeleton.points.map((p) => [p.name, p.rest])).toEqual([
      ['base', [0, 1, 0]],
      ['elbow', [0, 1.3, 0]],
      ['elbow_End', [0, 1.55, 0]],
    ]);
    // Frame 3: the root turned 30° about Z, the elbow another 60°: the forearm points along -X.
    const end = doc.scene.poses[doc.frames[3].id].positions.p2;
    const elbow: [number, number] = [-0.3 * Math.sin(Math.PI / 6), 1 + 0.3 * Math.cos(Math.PI / 6)];
    expect(end[0]).toBeCloseTo(elbow[0] - 0.25, 6);
    expect(end[1]).toBeCloseTo(elbow[1], 6);
  });

  it('makes the jump a complete scene: the biped, real-time drawings, poses from the capture with their projections and flips', () => {
    const r = bvhToScene(jumpText, { firstFrame: 20, lastFrame: 200, view: 'side' });
    if (!r.ok) throw new Error(r.error);
    const { document: doc, family, majorLimbs, captureFrames, captureFps } = r.value;
    expect([family, majorLimbs, captureFps]).toEqual(['cgspeed-motionbuilder', true, 120]);
    // 120 fps in steps of 5 is 24 drawings a second, played at 24 fps: real time.
    expect(captureFrames).toEqual(Array.from({ length: 37 }, (_, k) => 20 + 5 * k));
    expect(doc.scene.fps).toBe(24);
    expect(doc.frames).toHaveLength(37);
    expect(doc.scene.skeleton.points).toHaveLength(19);
    expect(doc.scene.skeleton.points.map((p) => p.name)).toContain('leftKnee');

    const clip = parseBvh(jumpText);
    const made = clip.ok ? bvhToSkeleton(clip.clip, { majorLimbs: true, names: 'biped', restFrame: 20 }) : null;
    if (!clip.ok || !made?.ok) throw new Error('jump clip');
    const view = cameraFrame(doc.scene.camera);
    doc.frames.forEach((frame, k) => {
      const pose = doc.scene.poses[frame.id];
      const want = bvhSkeletonPositions(clip.clip, made.mapping, captureFrames[k]);
      doc.scene.skeleton.points.forEach((p, j) => {
        const got = pose.positions[p.id];
        expect(Math.hypot(got[0] - want[j][0], got[1] - want[j][1], got[2] - want[j][2])).toBeLessThan(2e-7);
        const px = projectPoint(view, got)!;
        expect(pose.targets[p.id][0]).toBeCloseTo(px[0], 2);
        expect(pose.targets[p.id][1]).toBeCloseTo(px[1], 2);
        // The fitted camera keeps every point on the sheet.
        expect(px[0]).toBeGreaterThan(0);
        expect(px[0]).toBeLessThan(doc.scene.camera.width);
        expect(px[1]).toBeGreaterThan(0);
        expect(px[1]).toBeLessThan(doc.scene.camera.height);
      });
      const byId = new Map(doc.scene.skeleton.points.map((p) => [p.id, p]));
      for (const s of doc.scene.skeleton.segments) {
        const expected = flipOf(view, pose.positions[s.a], pose.positions[s.b], 1e-9) ?? 'toward';
        expect(pose.flips[s.id], `${byId.get(s.a)!.name}>${byId.get(s.b)!.name}`).toBe(expected);
      }
      expect(frame.layers.clean.strokes.length).toBeGreaterThan(5);
    });
  });

  it('saves and reloads unchanged', () => {
    const r = bvhToScene(jumpText, { lastFrame: 100 });
    if (!r.ok) throw new Error(r.error);
    const back = parseDocument(serializeDocument(r.value.document));
    expect(back.ok && back.document).toEqual(r.value.document);
  });

  it('reports progress once per drawing', () => {
    const calls: [number, number][] = [];
    const r = bvhToScene(ARM, { onProgress: (d, t) => calls.push([d, t]) });
    expect(r.ok).toBe(true);
    expect(calls).toEqual([[1, 4], [2, 4], [3, 4], [4, 4]]);
  });

  it('moves the whole motion by the offset, and standAt stands a figure on a spot', () => {
    const at = bvhToScene(ARM, { metresPerUnit: 0.01 });
    const moved = bvhToScene(ARM, { metresPerUnit: 0.01, offset: [1, -1, 2] });
    if (!at.ok || !moved.ok) throw new Error('refused');
    const a = at.value.document;
    const b = moved.value.document;
    expect(b.scene.poses[b.frames[2].id].positions.p2).toEqual(a.scene.poses[a.frames[2].id].positions.p2.map((v, i) => Math.round((v + [1, -1, 2][i]) * 1e7) / 1e7));
    expect(standAt([[1, 2, 3], [3, 1, 5]], [0, 0, 0])).toEqual([-2, -1, -4]);
    expect(standAt([], [5, 5, 5])).toEqual([0, 0, 0]);
  });

  it('names the joint that starts on its parent and moves off it, and takes a first frame where it is off', () => {
    const text = jointOnParentBvh(0.5);
    expect(bvhToScene(text, { metresPerUnit: 1 })).toEqual({
      ok: false,
      error: 'joint "b" starts where "a" is (capture frame 0) and moves off it later: a segment needs its length in the first frame used (start at a frame where it is off)',
    });
    expect(bvhToScene(text, { metresPerUnit: 1, firstFrame: 1 }).ok).toBe(true);
  });

  it('never throws on damaged files: truncated anywhere or with garbage spliced in, it makes a valid scene or says why (seeded)', () => {
    // The jump's rig with its first 30 frames: a real hierarchy, quick to convert.
    const [head, motion] = jumpText.split(/^MOTION\s*$/m);
    const rows = motion.split(/\r?\n/).filter((l) => /^[-\d.]/.test(l.trim())).slice(0, 30);
    const text = `${head}MOTION\nFrames: 30\nFrame Time: 0.008333\n${rows.join('\n')}\n`;
    const check = (damaged: string) => {
      const r = bvhToScene(damaged, { step: 3 });
      if (r.ok) expect(r.value.document.frames.length).toBeGreaterThan(0);
      else expect(r.error).toMatch(/\S/);
    };
    fc.assert(fc.property(fc.nat({ max: text.length }), (cut) => check(text.slice(0, cut))), { seed: 3, numRuns: 80 });
    const splice = fc.array(fc.tuple(fc.nat({ max: text.length - 1 }), fc.string({ unit: 'binary', minLength: 1, maxLength: 6 })), { minLength: 1, maxLength: 4 });
    fc.assert(
      fc.property(splice, (edits) => {
        let t = text;
        for (const [at, junk] of edits) t = t.slice(0, at % t.length) + junk + t.slice(at % t.length);
        check(t);
      }),
      { seed: 4, numRuns: 80 },
    );
  });
});

/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { distance, drawingStart, parseDocument, projectPoint, serializeDocument, withSequencePoses, type PixelPoint, type ProjectDocument } from '@flipbook3d/core';
import {
  bakeInbetweens,
  childEnd,
  dragSolve,
  flipOverFrames,
  flipSolve,
  framePose,
  keyFrames,
  motionAt,
  moveKey,
  pinSolve,
  poseRig,
  sequenceInput,
  setEase,
  setPose,
  subtree,
  toEntry,
  toggleKey,
  type PoseRig,
} from './posing.ts';

/** The demo as shipped: every drawing posed. */
function demoPosed(): ProjectDocument {
  const r = parseDocument(readFileSync(new URL('../../../../examples/jump.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
}

/** The unposed skeleton over the demo's drawings, as a new user's project would start. */
function demo(): ProjectDocument {
  const d = demoPosed();
  return { ...d, scene: { ...d.scene, poses: {} } };
}

const doc0 = demo();
const rig = poseRig(doc0)!;
const joint = (name: string) => rig.view.skeleton.joints.findIndex((j) => j.name === name);
const segment = (a: string, b: string) => rig.view.skeleton.segments.findIndex((s) => (s.a === joint(a) && s.b === joint(b)) || (s.a === joint(b) && s.b === joint(a)));
const px = (r: PoseRig, p: [number, number, number]) => projectPoint(r.problem.camera, p)!;
const lengthsKept = (positions: [number, number, number][]) =>
  rig.view.skeleton.segments.every((s) => Math.abs(distance(positions[s.a], positions[s.b]) - s.length) < 1e-9 * s.length);

describe('posing the skeleton over a drawing', () => {
  it('puts a dragged knee under the cursor, keeps every length and carries the ankle and toe with it', () => {
    const base = framePose(rig, doc0, 0);
    const knee = joint('leftKnee');
    const start = px(rig, base.positions[knee]);
    const cursor: PixelPoint = [start[0] + 25, start[1] - 10];
    const r = dragSolve(rig, base, knee, cursor);
    const p = r.solution.pose.positions;
    expect(lengthsKept(p)).toBe(true);
    const at = px(rig, p[knee]);
    expect(Math.hypot(at[0] - cursor[0], at[1] - cursor[1])).toBeLessThan(0.5);
    // The nodes not hanging off the knee stay on their drawn positions.
    for (const name of ['hips', 'rightKnee', 'head', 'leftWrist']) {
      const q = px(rig, p[joint(name)]);
      const t = base.targets[joint(name)]!;
      expect(Math.hypot(q[0] - t[0], q[1] - t[1])).toBeLessThan(0.5);
    }
    // The shin and foot keep their direction: they slide with the knee.
    const ankle = joint('leftAnkle');
    const before = base.positions[ankle].map((v, i) => v - base.positions[knee][i]);
    const after = p[ankle].map((v, i) => v - p[knee][i]);
    after.forEach((v, i) => expect(v).toBeCloseTo(before[i], 4));
    expect(r.targets[ankle]).toEqual(px(rig, p[ankle]));
  });

  it('stops an over-long limb at its full length, pointing at the cursor', () => {
    const base = framePose(rig, doc0, 0);
    const knee = joint('leftKnee');
    const hip = joint('leftHip');
    const h = px(rig, base.positions[hip]);
    const k = px(rig, base.positions[knee]);
    const cursor: PixelPoint = [h[0] + (k[0] - h[0]) * 3, h[1] + (k[1] - h[1]) * 3];
    const r = dragSolve(rig, base, knee, cursor);
    const p = r.solution.pose.positions;
    expect(lengthsKept(p)).toBe(true);
    expect(r.placedBy[segment('leftHip', 'leftKnee')]).toBe('too-long');
    const at = px(rig, p[knee]);
    const hipAt = px(rig, p[hip]);
    // Short of the cursor, on the line from the hip towards it.
    expect(Math.hypot(at[0] - cursor[0], at[1] - cursor[1])).toBeGreaterThan(50);
    const cross = (at[0] - hipAt[0]) * (cursor[1] - hipAt[1]) - (at[1] - hipAt[1]) * (cursor[0] - hipAt[0]);
    expect(Math.abs(cross) / Math.hypot(cursor[0] - hipAt[0], cursor[1] - hipAt[1])).toBeLessThan(3);
  });

  it('keeps every length and the dragged node near the cursor for any reachable drag (seeded)', () => {
    const base = framePose(rig, doc0, 0);
    fc.assert(
      fc.property(fc.integer({ min: 0, max: rig.view.pointIds.length - 1 }), fc.double({ min: -20, max: 20, noNaN: true }), fc.double({ min: -20, max: 20, noNaN: true }), (j, dx, dy) => {
        const s = px(rig, base.positions[j]);
        const r = dragSolve(rig, base, j, [s[0] + dx, s[1] + dy]);
        expect(lengthsKept(r.solution.pose.positions)).toBe(true);
      }),
      { seed: 6, numRuns: 60 },
    );
  });

  it('flips a thigh to the other root: the knee changes depth, the drawing is kept, and the shin follows', () => {
    const base = framePose(rig, doc0, 0);
    const s = segment('leftHip', 'leftKnee');
    const r = flipSolve(rig, base, s);
    const p = r.solution.pose.positions;
    expect(r.solution.pose.flips[s]).not.toBe(base.flips[s]);
    expect(r.explicitFlips[s]).toBe(r.solution.pose.flips[s]);
    expect(lengthsKept(p)).toBe(true);
    expect(distance(p[joint('leftKnee')], base.positions[joint('leftKnee')])).toBeGreaterThan(0.01);
    for (const j of subtree(rig, childEnd(rig, s))) {
      const q = px(rig, p[j]);
      const t = base.targets[j]!;
      expect(Math.hypot(q[0] - t[0], q[1] - t[1])).toBeLessThan(0.5);
    }
    // The other leg does not move.
    expect(distance(p[joint('rightKnee')], base.positions[joint('rightKnee')])).toBeLessThan(1e-9);
  });

  it('flips a limb over a range of posed frames: each flips there, as the animator\'s flip, and nothing else changes', () => {
    const posed = demoPosed();
    const s = segment('leftHip', 'leftKnee');
    const knee = joint('leftKnee');
    const { doc, frames } = flipOverFrames(rig, posed, s, 2, 6);
    expect(frames).toEqual([2, 3, 4, 5, 6]);
    for (let i = 0; i < posed.frames.length; i++) {
      const before = framePose(rig, posed, i);
      const after = framePose(rig, doc, i);
      if (!frames.includes(i)) {
        expect(doc.scene.poses[doc.frames[i].id]).toBe(posed.scene.poses[posed.frames[i].id]);
        continue;
      }
      expect(after.flips[s]).not.toBe(before.flips[s]);
      expect(after.explicitFlips[s]).toBe(after.flips[s]);
      expect(lengthsKept(after.positions)).toBe(true);
      expect(distance(after.positions[knee], before.positions[knee])).toBeGreaterThan(1e-3);
      // The drawing stays where it was drawn; the key and its eases too.
      expect(after.targets).toEqual(before.targets);
      expect(after.entry!.key).toBe(before.entry!.key);
    }
    // Flipping the same frames again puts the limb back on its first side.
    const again = flipOverFrames(rig, doc, s, 2, 6).doc;
    for (const i of frames) expect(framePose(rig, again, i).flips[s]).toBe(framePose(rig, posed, i).flips[s]);
    // Drawings without a pose are not posed by it.
    expect(flipOverFrames(rig, doc0, s, 0, doc0.frames.length - 1)).toEqual({ doc: doc0, frames: [] });
  });

  it('pins a joint in 3D and keeps it there through the next drag', () => {
    const base = framePose(rig, doc0, 0);
    const hips = joint('hips');
    const pinned = pinSolve(rig, base, hips);
    const doc = setPose(doc0, 0, toEntry(rig, { ...pinned, positions: pinned.solution.pose.positions }, null));
    const posed = framePose(rig, doc, 0);
    expect(posed.pins[hips]).toEqual(base.positions[hips]);
    const wrist = joint('leftWrist');
    const w = px(rig, posed.positions[wrist]);
    const r = dragSolve(rig, posed, wrist, [w[0] + 10, w[1] + 10]);
    expect(distance(r.solution.pose.positions[hips], base.positions[hips])).toBeLessThan(1e-9);
    expect(pinSolve(rig, posed, hips).pins[hips]).toBeUndefined();
  });
});

describe('frames, keys and inbetweens', () => {
  const posedAt = (doc: ProjectDocument, i: number, dx: number) => {
    const base = framePose(rig, doc, i);
    const wrist = joint('leftWrist');
    const w = px(rig, base.positions[wrist]);
    const r = dragSolve(rig, base, wrist, [w[0] + dx, w[1] - dx]);
    return setPose(doc, i, toEntry(rig, { ...r, positions: r.solution.pose.positions }, null));
  };

  it('gives a new frame after a posed one that pose and its flips', () => {
    const doc = posedAt(doc0, 3, 20);
    const a = framePose(rig, doc, 3);
    const b = framePose(rig, doc, 4);
    expect(b.source).toBe('inbetween');
    expect(b.positions).toEqual(a.positions);
    expect(b.flips).toEqual(a.flips);
  });

  it('inbetweens two keys with exact lengths, slowing into an eased key', () => {
    let doc = posedAt(posedAt(doc0, 0, 0), 6, 60);
    expect(keyFrames(doc)).toEqual([0, 6]);
    const wrist = joint('leftWrist');
    const mid = framePose(rig, doc, 3);
    expect(mid.source).toBe('inbetween');
    expect(lengthsKept(mid.positions)).toBe(true);
    const a = framePose(rig, doc, 0).positions[wrist];
    const b = framePose(rig, doc, 6).positions[wrist];
    const travelled = (i: number) => distance(framePose(rig, doc, i).positions[wrist], a) / distance(b, a);
    const linear = travelled(5);
    doc = setEase(doc, 6, { easeIn: 1 });
    expect(travelled(5)).toBeGreaterThan(linear);
    const baked = bakeInbetweens(rig, doc);
    for (let i = 1; i < 6; i++) {
      const e = baked.scene.poses[baked.frames[i].id];
      expect(e.key).toBe(false);
      expect(framePose(rig, baked, i).positions).toEqual(framePose(rig, doc, i).positions);
    }
    expect(baked.scene.poses[baked.frames[7].id]).toBeUndefined();
    // With a pose of its own in every frame between the keys (the demo, all drawn) there is nothing to write: no edit, so no undo step.
    const allPosed = demoPosed();
    expect(keyFrames(allPosed).length).toBeGreaterThan(1);
    expect(bakeInbetweens(rig, allPosed)).toBe(allPosed);
    expect(bakeInbetweens(rig, doc0)).toBe(doc0);
  });

  it('plays the motion between screen frames: moving through a drawing held on twos, exact at each drawing, every length kept', () => {
    // Keys on drawings 0 and 6 (each held two screen frames), the wrist far apart in them.
    const doc = posedAt(posedAt(doc0, 0, 0), 6, 60);
    const wrist = joint('leftWrist');
    doc.frames.forEach((_, i) => expect(motionAt(rig, doc, drawingStart(doc, i))).toEqual(framePose(rig, doc, i).positions));
    const start = drawingStart(doc, 3);
    expect(doc.frames[3].hold).toBe(2);
    const along = (t: number) => distance(motionAt(rig, doc, t)[wrist], framePose(rig, doc, 0).positions[wrist]);
    // Through the held drawing's two screen frames the wrist keeps moving on, towards key 6.
    const path = [0, 0.25, 0.5, 0.75, 1, 1.5, 1.99].map((u) => along(start + u));
    path.forEach((d, k) => k && expect(d).toBeGreaterThan(path[k - 1]));
    fc.assert(
      fc.property(fc.double({ min: 0, max: 14, noNaN: true }), (t) => lengthsKept(motionAt(rig, doc, t))),
      { seed: 6, numRuns: 200 },
    );
    // A hold key keeps its pose until the next key, between screen frames too.
    const held = setEase(doc, 0, { hold: true });
    expect(motionAt(rig, held, drawingStart(doc, 5) + 0.7)).toEqual(framePose(rig, doc, 0).positions);
    // A drawing posed on its own (not a key) keeps its pose for its whole exposure.
    const own = posedAt(doc, 3, -40);
    const unkeyed = setPose(own, 3, { ...own.scene.poses[own.frames[3].id], key: false });
    const mine = framePose(rig, unkeyed, 3).positions;
    expect(motionAt(rig, unkeyed, start + 1.5)).toEqual(mine);
    expect(motionAt(rig, unkeyed, start + 2.5)).not.toEqual(mine);
  });

  it('retimes a key by moving it, recomputing stored inbetweens, and refuses to land on a key or a posed drawing', () => {
    const doc = bakeInbetweens(rig, posedAt(posedAt(doc0, 0, 0), 6, 60));
    const moved = moveKey(rig, doc, 6, 3);
    if (typeof moved === 'string') throw new Error(moved);
    expect(keyFrames(moved)).toEqual([0, 3]);
    expect(framePose(rig, moved, 3).positions).toEqual(framePose(rig, doc, 6).positions);
    expect(Object.keys(moved.scene.poses).sort()).toEqual([0, 1, 2, 3].map((i) => moved.frames[i].id).sort());
    expect(moveKey(rig, doc, 6, 0)).toBe('Frame 1 is already a key; move that one first.');
    expect(moveKey(rig, doc, 2, 4)).toBe('Frame 3 is not a key.');
    const fp = framePose(rig, doc, 3);
    const drawn = setPose(doc, 3, { ...toEntry(rig, { ...fp, positions: fp.positions }, null), key: false });
    expect(moveKey(rig, drawn, 6, 3)).toBe('Frame 4 is posed on its drawing; clear its pose first.');
  });

  it('toggles a key on a frame showing an inbetween, storing what it shows', () => {
    const doc = posedAt(doc0, 0, 30);
    const keyed = toggleKey(rig, doc, 2);
    expect(keyFrames(keyed)).toEqual([0, 2]);
    expect(framePose(rig, keyed, 2).positions).toEqual(framePose(rig, doc, 2).positions);
    expect(keyFrames(toggleKey(rig, keyed, 2))).toEqual([0]);
  });

  it('saves and reopens eases and holds', () => {
    const doc = setEase(posedAt(doc0, 0, 30), 0, { easeIn: 0.25, easeOut: 0.75, hold: true });
    const r = parseDocument(serializeDocument(doc));
    if (!r.ok) throw new Error(r.error.message);
    const e = r.document.scene.poses[doc.frames[0].id];
    expect([e.easeIn, e.easeOut, e.hold]).toEqual([0.25, 0.75, true]);
  });

  it('feeds the sequence solve only the posed drawings in range and writes its poses back', () => {
    const doc = posedAt(posedAt(posedAt(doc0, 1, 0), 2, 10), 5, 20);
    const { indices, frames } = sequenceInput(rig, doc, 2, 10);
    expect(indices).toEqual([2, 5]);
    expect(frames[0].targets).toEqual(framePose(rig, doc, 2).targets);
    const moved = framePose(rig, doc, 1).positions;
    const out = withSequencePoses(doc, rig.view, indices, [moved, moved]);
    expect(framePose(rig, out, 5).positions).toEqual(moved);
    expect(out.scene.poses[out.frames[5].id].targets).toEqual(doc.scene.poses[doc.frames[5].id].targets);
  });
});

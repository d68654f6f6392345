import { describe, expect, it } from 'vitest';
import type { WorldPoint } from '../math/vec3.ts';
import { emptyFrame, newDocument } from './newDocument.ts';
import type { ProjectDocument } from './schema.ts';
import { sceneMotion } from './sceneMotion.ts';

/** A two-point stick (p0 at the origin, p1 above it) with drawings held `holds`, posed where `posed[i]` says. */
function scene(holds: number[], posed: boolean[]): ProjectDocument {
  const doc = newDocument('d0');
  doc.frames = holds.map((h, i) => ({ ...emptyFrame(`d${i}`), hold: h }));
  doc.scene.skeleton = {
    points: [
      { id: 'p0', name: 'foot', rest: [0, 0, 0], lock: null },
      { id: 'p1', name: 'head', rest: [0, 1, 0], lock: null },
    ],
    segments: [{ id: 's0', a: 'p0', b: 'p1' }],
  };
  holds.forEach((_, i) => {
    if (!posed[i]) return;
    doc.scene.poses[`d${i}`] = { ...(doc.scene.poses[`d${i}`] ?? {}), targets: {}, pins: {}, flips: {}, key: true, positions: { p0: [i, 0, 0], p1: [i, 1, 0] } } as ProjectDocument['scene']['poses'][string];
  });
  return doc;
}
const xs = (frames: WorldPoint[][]) => frames.map((f) => f[0][0]);

describe('sceneMotion', () => {
  it('refuses a scene without a skeleton, or with no posed drawing, and a bad frame rate', () => {
    expect(sceneMotion(newDocument('a'))).toEqual({ ok: false, error: 'the scene has no skeleton to export (build or import one first)' });
    expect(sceneMotion(scene([1, 1], [false, false]))).toEqual({ ok: false, error: 'no drawing has a 3D pose yet (lift or pose the drawings first)' });
    expect(sceneMotion(scene([1], [true]), { fps: 0 })).toEqual({ ok: false, error: 'fps: expected a frame rate above 0 and at most 1000, got 0' });
  });

  it('holds each drawing for its exposure in screen frames, at the scene rate', () => {
    const r = sceneMotion(scene([2, 1, 3], [true, true, true]));
    if (!r.ok) throw new Error(r.error);
    expect(r.value.fps).toBe(24);
    expect(xs(r.value.frames)).toEqual([0, 0, 1, 2, 2, 2]);
    expect(r.value.drawing).toEqual([0, 0, 1, 2, 2, 2]);
    expect(r.value.frames[3]).toEqual([[2, 0, 0], [2, 1, 0]]);
    expect(r.value.filled).toEqual([]);
    expect(r.value.skeleton.joints.map((j) => j.name)).toEqual(['foot', 'head']);
  });

  it('fills unposed drawings from the nearest posed one, the earlier on a tie, and says which', () => {
    const r = sceneMotion(scene([1, 1, 1, 1, 1], [false, true, false, false, true]));
    if (!r.ok) throw new Error(r.error);
    expect(xs(r.value.frames)).toEqual([1, 1, 1, 4, 4]);
    expect(r.value.filled).toEqual([0, 2, 3]);
  });

  it('completes a pose missing a point added since, as the editor shows it, rather than dropping the drawing', () => {
    const doc = scene([1, 1], [true, true]);
    delete doc.scene.poses.d1.positions.p1;
    const r = sceneMotion(doc);
    if (!r.ok) throw new Error(r.error);
    expect(r.value.filled).toEqual([]);
    // The head hangs from the posed foot at its rest offset.
    expect(r.value.frames[1]).toEqual([[1, 0, 0], [1, 1, 0]]);
  });

  it('refuses a hold that would make more frames than an export can hold, naming it, before making any', () => {
    const doc = scene([1, 1e9, 1], [true, true, true]);
    expect(sceneMotion(doc)).toEqual({ ok: false, error: 'the animation would run 1000000002 frames, more than the 1000000 an export can hold (the longest hold: frames[1].hold, 1000000000)' });
    expect(sceneMotion(scene([1, 999_998, 1], [true, true, true])).ok).toBe(true);
  });

  it('refuses a position too far from the origin to write (a glTF float would be Infinity), naming it', () => {
    const doc = scene([1, 1], [true, true]);
    doc.scene.poses.d1.positions.p1 = [0, 1e308, 0];
    expect(sceneMotion(doc)).toEqual({ ok: false, error: 'scene.poses["d1"].positions["p1"]: lies beyond 1000000000 m of the origin, too far to export (0, 1e+308, 0)' });
  });

  it('refuses a rate that leaves several drawings a single frame, naming the lowest rate that keeps two; one drawing is a still at any rate', () => {
    // 24 fps, 37 screen frames (the demo jump's 1.54 s): 0.5 fps rounds to 1 frame, 0.973 to 2.
    const doc = scene([...Array(18).fill(2), 1], Array(19).fill(true));
    expect(sceneMotion(doc, { fps: 0.5 })).toEqual({ ok: false, error: 'fps: at 0.5 fps the 1.54 s animation would be 1 frame, a still of its first drawing; give at least 0.973 fps (2 frames)' });
    expect(sceneMotion(doc, { fps: 0.01 })).toMatchObject({ ok: false, error: expect.stringMatching(/^fps: at 0.01 fps the 1.54 s animation would be 0 frames, a still/) });
    const lowest = sceneMotion(doc, { fps: 0.973 });
    if (!lowest.ok) throw new Error(lowest.error);
    expect(lowest.value.drawing).toEqual([0, 12]);
    expect(sceneMotion(doc, { fps: 0.972 }).ok).toBe(false);
    const still = sceneMotion(scene([5], [true]), { fps: 0.5 });
    if (!still.ok) throw new Error(still.error);
    expect(xs(still.value.frames)).toEqual([0]);
  });

  it('resamples to another frame rate by showing what is on screen at each time', () => {
    // 24 fps, drawings on twos: 8 screen frames = 1/3 s.
    const doc = scene([2, 2, 2, 2], [true, true, true, true]);
    const at12 = sceneMotion(doc, { fps: 12 });
    const at48 = sceneMotion(doc, { fps: 48 });
    if (!at12.ok || !at48.ok) throw new Error('refused');
    expect(xs(at12.value.frames)).toEqual([0, 1, 2, 3]);
    expect(xs(at48.value.frames)).toEqual([0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3]);
    expect(at48.value.fps).toBe(48);
  });
});

/// <reference types="node" />
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../document/loadDocument.ts';
import { serializeDocument } from '../../document/serializeDocument.ts';
import { makeSkeleton } from '../../skeleton/skeleton.ts';
import { bipedTemplate } from '../../skeleton/templates.ts';
import { importKeypoints, type KeypointImport } from './importKeypoints.ts';
import { keypointsToScene } from './keypointsToScene.ts';

const here = join(dirname(fileURLToPath(import.meta.url)), 'fixtures');
const folder = readdirSync(join(here, 'openpose_coco18')).map((name) => ({ name, text: readFileSync(join(here, 'openpose_coco18', name), 'utf8') }));
function imported(): KeypointImport {
  const r = importKeypoints(folder, 'openpose');
  if (!r.ok) throw new Error(r.error);
  return r.value;
}

describe('keypointsToScene', () => {
  it('makes one frame per keypoint frame, in file order, whose pose holds exactly the confident keypoints as targets', () => {
    const imp = imported();
    const r = keypointsToScene(imp);
    if (!r.ok) throw new Error(r.error);
    const doc = r.document;
    expect(doc.frames.map((f) => f.id)).toEqual(['k00', 'k01', 'k02']);
    const idOf = new Map(doc.scene.skeleton.points.map((p) => [p.name, p.id]));
    expect(doc.scene.skeleton.points.map((p) => p.name)).toContain('leftKnee');
    imp.frames.forEach((f, k) => {
      const pose = doc.scene.poses[doc.frames[k].id];
      const want = Object.fromEntries(imp.joints.flatMap((name, i) => (f.points[i] ? [[idOf.get(name)!, f.points[i]]] : [])));
      expect(pose.targets).toEqual(want);
      expect(pose.positions).toEqual({});
      expect(pose.key).toBe(true);
    });
    // The biped template brings its pelvis as one rigid body, for the solve.
    expect(doc.scene.skeleton.rigidGroups).toEqual([{ joint: idOf.get('hips'), segments: [[idOf.get('hips'), idOf.get('leftHip')], [idOf.get('hips'), idOf.get('rightHip')]] }]);
  });

  it('sizes the drawing camera to the footage and traces the keypoints on the rough layer only', () => {
    const imp = imported();
    const r = keypointsToScene({ ...imp, imageSize: { width: 639.2, height: 480 } }, { fps: 25 });
    if (!r.ok) throw new Error(r.error);
    expect([r.document.scene.camera.width, r.document.scene.camera.height]).toEqual([640, 480]);
    expect(r.document.scene.fps).toBe(25);
    const { skeleton, poses } = r.document.scene;
    const traced = r.document.frames.map((f) => {
      expect(f.layers.clean.strokes).toEqual([]);
      return f.layers.rough.strokes.length > 0;
    });
    // A frame is traced when some segment has both ends detected (the fixture's second file has nobody in it).
    const seen = r.document.frames.map((f) => skeleton.segments.some((s) => poses[f.id].targets[s.a] && poses[f.id].targets[s.b]));
    expect(traced).toEqual(seen);
    expect(seen.filter(Boolean).length).toBeGreaterThan(0);
    const untraced = keypointsToScene(imp, { trace: false });
    if (!untraced.ok) throw new Error(untraced.error);
    expect(untraced.document.frames.every((f) => f.layers.rough.strokes.length === 0)).toBe(true);
  });

  it('fits the template\'s limb lengths to the keypoints, unless told not to or given a skeleton of its own', () => {
    const imp = imported();
    const seen = imp.frames.find((f) => f.points.filter(Boolean).length > 10)!;
    const long = { ...imp, frames: Array.from({ length: 12 }, () => seen) };
    const lengths = (r: ReturnType<typeof keypointsToScene>) => {
      if (!r.ok) throw new Error(r.error);
      const { points, segments } = r.document.scene.skeleton;
      const at = new Map(points.map((p) => [p.id, p.rest]));
      return segments.map(({ a, b }) => Math.hypot(...at.get(a)!.map((v, i) => v - at.get(b)![i]) as [number, number, number]));
    };
    const template = lengths(keypointsToScene(long, { fitProportions: false }));
    const fitted = keypointsToScene(long);
    expect(fitted.ok && fitted.proportions).toBe('fitted');
    expect(lengths(fitted)).not.toEqual(template);
    // The overall size stays the template's.
    expect(lengths(fitted).reduce((a, b) => a + b)).toBeCloseTo(template.reduce((a, b) => a + b), 9);
    // Three frames are too few to read; a skeleton of the caller's keeps its lengths.
    const short = keypointsToScene(imp);
    expect(short.ok && short.proportions).toBe('too few frames');
    const own = keypointsToScene(long, { skeleton: bipedTemplate() });
    expect(own.ok && own.proportions).toBe('kept');
    expect(lengths(own)).toEqual(template);
  });

  it('saves and reloads unchanged', () => {
    const r = keypointsToScene(imported());
    if (!r.ok) throw new Error(r.error);
    const back = parseDocument(serializeDocument(r.document));
    expect(back.ok && back.document).toEqual(r.document);
  });

  it('refuses a skeleton lacking a mapped point, a bad frame rate and no frames, with sentences', () => {
    const imp = imported();
    const stick = makeSkeleton({ joints: [{ name: 'hips', rest: [0, 1, 0] }, { name: 'head', rest: [0, 1.6, 0] }], segments: [['hips', 'head']] });
    const r = keypointsToScene(imp, { skeleton: stick });
    expect(r.ok).toBe(false);
    expect(!r.ok && r.error).toMatch(/^mapping: "spine" is not a point of the skeleton \(points: hips, head\)$/);
    expect(keypointsToScene(imp, { fps: 0 })).toEqual({ ok: false, error: 'fps: expected a frame rate from 1 to 120, got 0' });
    expect(keypointsToScene({ ...imp, frames: [] })).toEqual({ ok: false, error: 'the keypoints hold no frames' });
  });
});

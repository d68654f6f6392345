/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseDocument } from '../document/loadDocument.ts';
import { sceneSampler } from '../animation/sceneSampler.ts';
import { cameraFrame, projectPoint, type Camera } from '../camera/camera.ts';
import { mat4Compose, mat4TransformPoint, quatFromEulerXYZ } from '../math/mat4.ts';
import { celDrawingAt, celOnDrawingPlane, celSize, type CelShape } from './celLayer.ts';

function v5() {
  const r = parseDocument(readFileSync(new URL('../document/fixtures/v5.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
}

describe('cel layers', () => {
  const doc = v5(); // drawing a held 1 frame, drawing b held 2; a 640 x 480 sheet
  const shape = (offset: number): CelShape => ({ kind: 'cel', layer: 'clean', width: 1.6, offset, overlay: false });

  it('show the drawing on screen, held for its exposure, clamped at both ends', () => {
    expect([-1, 0, 1, 2, 2.5, 3, 10].map((t) => celDrawingAt(doc, shape(0), t))).toEqual([0, 0, 1, 1, 1, 1, 1]);
  });

  it('shift in time by their offset', () => {
    expect([0, 1, 2, 3].map((t) => celDrawingAt(doc, shape(1), t))).toEqual([0, 0, 1, 1]);
    expect([0, 1].map((t) => celDrawingAt(doc, shape(-1), t))).toEqual([1, 1]);
  });

  it('are sampled with the strokes of their own layer on the drawing they show', () => {
    const sampler = sceneSampler(doc); // the fixture's cel: clean layer, offset 1
    const at = (t: number) => sampler.sample(t).byId.get('cel')!.cel!;
    expect([0, 1, 2].map((t) => at(t).strokes.map((s) => s.id))).toEqual([['s1'], ['s1'], ['s2']]);
    expect(at(2)).toMatchObject({ drawing: 1, sheet: { width: 640, height: 480 }, size: { width: 1.6, height: 1.2 } });
    expect(sampler.sample(0).byId.get('thigh')!.cel).toBeNull();
    const rough = { ...doc, scene: { ...doc.scene, objects: doc.scene.objects.map((o) => (o.id === 'cel' ? { ...o, shape: { ...shape(0), layer: 'rough' as const } } : o)) } };
    expect(sceneSampler(rough).sample(1).byId.get('cel')!.cel!.strokes).toEqual([]);
  });

  it('keep the sheet\'s aspect', () => {
    expect(celSize(doc, shape(0))).toEqual({ width: 1.6, height: 1.2 });
    expect(celSize(doc, { ...shape(0), width: 2 })).toEqual({ width: 2, height: 1.5 });
  });

  it('placed on the drawing plane, cover the sheet exactly as the drawing camera sees it', () => {
    const cameras: Camera[] = [
      { projection: 'perspective', position: [-4, 1.2, 0.5], target: [0, 1, 0], up: [0, 1, 0], fovY: 35, width: 1920, height: 1080 },
      { projection: 'orthographic', position: [1, 3, 5], target: [0, 1, 0], up: [0, 1, 0.2], viewHeight: 2.5, width: 640, height: 480 },
    ];
    for (const camera of cameras) {
      const place = celOnDrawingPlane(camera);
      const size = celSize({ ...doc, scene: { ...doc.scene, camera } }, { ...shape(0), width: place.width });
      const world = mat4Compose(place.position, quatFromEulerXYZ(place.rotation), [1, 1, 1]);
      const frame = cameraFrame(camera);
      const corners: [number, number][] = [[-1, 1], [1, 1], [1, -1], [-1, -1], [0, 0]];
      const pixels = corners.map(([sx, sy]) => projectPoint(frame, mat4TransformPoint(world, [(sx * size.width) / 2, (sy * size.height) / 2, 0]))!);
      const want = [[0, 0], [camera.width, 0], [camera.width, camera.height], [0, camera.height], [camera.width / 2, camera.height / 2]];
      pixels.forEach((p, i) => {
        expect(p[0]).toBeCloseTo(want[i][0], 6);
        expect(p[1]).toBeCloseTo(want[i][1], 6);
      });
    }
  });
});

/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { cameraFrame, projectPoint } from '../camera/camera.ts';
import { parseDocument } from './loadDocument.ts';
import { aspectRatioOf, footageRect, sizeSheetToFootage } from './referenceFit.ts';
import type { ProjectDocument } from './schema.ts';

const demo = (): ProjectDocument => {
  const r = parseDocument(readFileSync(new URL('../../../../examples/jump.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
};
const portrait = { width: 450, height: 800 };

describe('footageRect', () => {
  it('shows portrait footage whole on a landscape sheet, full height and centred, with bars at the sides', () => {
    expect(footageRect(portrait, { width: 1920, height: 1080 }, 'contain')).toEqual({ x: 656.25, y: 0, width: 607.5, height: 1080 });
  });

  it('shows landscape footage on a portrait sheet full width with bars above and below, and footage of the sheet\'s shape over all of it', () => {
    expect(footageRect({ width: 1920, height: 1080 }, { width: 1080, height: 1920 }, 'contain')).toEqual({ x: 0, y: 656.25, width: 1080, height: 607.5 });
    expect(footageRect({ width: 1280, height: 720 }, { width: 1920, height: 1080 }, 'contain')).toEqual({ x: 0, y: 0, width: 1920, height: 1080 });
  });

  it('stretches footage over the whole sheet when told to, whatever its shape', () => {
    expect(footageRect(portrait, { width: 1920, height: 1080 }, 'stretch')).toEqual({ x: 0, y: 0, width: 1920, height: 1080 });
  });
});

describe('aspectRatioOf', () => {
  it('says a 450×800 footage stretched to 1920×1080 shows 3.16 times wider than it is, and one of the same shape 1', () => {
    expect(aspectRatioOf(portrait, { width: 1920, height: 1080 })).toBeCloseTo(3.1605, 4);
    expect(aspectRatioOf({ width: 1280, height: 720 }, { width: 1920, height: 1080 })).toBe(1);
  });
});

describe('sizeSheetToFootage', () => {
  it('refuses a footage size that is not whole pixels', () => {
    expect(sizeSheetToFootage(demo(), { width: 0, height: 800 })).toEqual({ ok: false, message: "The footage's size must be whole pixels from 1 to 100000 on a side, got 0×800." });
    expect(sizeSheetToFootage(demo(), { width: 450.5, height: 800 }).ok).toBe(false);
  });

  it('makes the demo\'s sheet the portrait footage\'s 450×800, narrowing the lens to the part the footage covered', () => {
    const doc = demo();
    const r = sizeSheetToFootage({ ...doc, reference: { kind: 'images', name: 'p.png', offset: 0, opacity: 0.5, visible: true, fit: 'stretch' } }, portrait);
    if (!r.ok) throw new Error(r.message);
    const { camera } = r.document.scene;
    expect([camera.width, camera.height]).toEqual([450, 800]);
    // The footage covered the full height: the lens keeps its vertical angle.
    expect(camera.projection === 'perspective' && camera.fovY).toBeCloseTo(doc.scene.camera.projection === 'perspective' ? doc.scene.camera.fovY : NaN, 12);
    expect(r.document.reference?.fit).toBe('contain');
    expect(r.offSheet).toBe(0);
  });

  it('keeps every posed joint on its drawing: the new camera projects it where the moved target is', () => {
    const doc = demo();
    const r = sizeSheetToFootage(doc, { width: 1080, height: 1920 });
    if (!r.ok) throw new Error(r.message);
    // 1080×1920 on 1920×1080: the part is 607.5 wide from x = 656.25, scaled by 1920/1080.
    const s = 1920 / 1080;
    const before = cameraFrame(doc.scene.camera);
    const after = cameraFrame(r.document.scene.camera);
    let worst = 0;
    let checked = 0;
    for (const [id, pose] of Object.entries(doc.scene.poses)) {
      for (const [p, pos] of Object.entries(pose.positions)) {
        const a = projectPoint(before, pos)!;
        const b = projectPoint(after, pos)!;
        worst = Math.max(worst, Math.hypot(b[0] - (a[0] - 656.25) * s, b[1] - a[1] * s));
        const t = pose.targets[p];
        if (t) expect(r.document.scene.poses[id].targets[p]).toEqual([(t[0] - 656.25) * s, t[1] * s]);
        checked++;
      }
    }
    expect(checked).toBeGreaterThan(100);
    expect(worst).toBeLessThan(1e-9);
    const stroke = doc.frames[0].layers.rough.strokes[0] ?? doc.frames[0].layers.clean.strokes[0];
    const moved = r.document.frames[0].layers.rough.strokes[0] ?? r.document.frames[0].layers.clean.strokes[0];
    const [x, y, p, t] = stroke.points[0];
    expect(moved.points[0]).toEqual([Math.round((x - 656.25) * s * 100) / 100, Math.round(y * s * 100) / 100, p, t]);
    expect(moved.size).toBe(Math.round(stroke.size * s * 100) / 100);
  });

  it('narrows an orthographic view by the share of the height the footage covered, and counts strokes left on the bars', () => {
    const doc = demo();
    const ortho: ProjectDocument = {
      ...doc,
      scene: { ...doc.scene, poses: {}, camera: { projection: 'orthographic', position: doc.scene.camera.position, target: doc.scene.camera.target, up: doc.scene.camera.up, width: 1920, height: 1080, viewHeight: 3 } },
      frames: [{ ...doc.frames[0], layers: { rough: { strokes: [{ id: 'bar', color: '#000000', size: 4, points: [[10, 500, 0.5, 0], [40, 520, 0.5, 8]] }] }, clean: { strokes: [] } } }],
    };
    // Wide footage: 1920×540 covers the full width and half the height.
    const r = sizeSheetToFootage(ortho, { width: 1920, height: 540 });
    if (!r.ok) throw new Error(r.message);
    expect(r.document.scene.camera).toMatchObject({ projection: 'orthographic', width: 1920, height: 540, viewHeight: 1.5 });
    expect(r.document.frames[0].layers.rough.strokes[0].points).toEqual([[10, 230, 0.5, 0], [40, 250, 0.5, 8]]);
    expect(r.offSheet).toBe(0);
    const narrow = sizeSheetToFootage(ortho, portrait);
    expect(narrow.ok && narrow.offSheet).toBe(1);
  });
});

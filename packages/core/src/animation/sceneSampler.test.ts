/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { parseDocument } from '../document/loadDocument.ts';
import { mat4TransformPoint, mat4TransformVector } from '../math/mat4.ts';
import { length } from '../math/vec3.ts';
import { hexToRgb, objectsInParentOrder, renderCameraAt, rgbToHex, sceneSampler } from './sceneSampler.ts';

function fixture() {
  const r = parseDocument(readFileSync(new URL('../document/fixtures/v4.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
}

describe('sceneSampler on the version 4 fixture', () => {
  const doc = fixture();
  const sampler = sceneSampler(doc);

  it('puts the skeleton in each drawing\'s pose, the drawing on screen following the holds', () => {
    expect(sampler.drawingPoses[0]).toEqual([[0, 1, 0], [0, 0.5, 0], [0, 0, 0]]);
    expect(sampler.drawingPoses[1]).toEqual([[0, 1, 0], [0.5, 1, 0], [0.5, 0.5, 0]]);
    expect(sampler.sample(2.5).drawing).toBe(1);
  });

  it('shows the nearest posed drawing on an unposed one, as the exporters do, and the rest pose when nothing is posed', () => {
    const { a: _a, ...onlyB } = doc.scene.poses;
    expect(sceneSampler({ ...doc, scene: { ...doc.scene, poses: onlyB } }).drawingPoses[0]).toEqual([[0, 1, 0], [0.5, 1, 0], [0.5, 0.5, 0]]);
    expect(sceneSampler({ ...doc, scene: { ...doc.scene, poses: {} } }).drawingPoses[1]).toEqual([[0, 1, 0], [0, 0.5, 0], [0, 0, 0]]);
  });

  it('carries the thigh cylinder onto its segment: centred on the thigh, its axis along it', () => {
    const at0 = sampler.sample(0).byId.get('thigh')!;
    expectVecClose(mat4TransformPoint(at0.world, [0, 0, 0]), [0, 0.75, 0], 1e-12);
    const at1 = sampler.sample(1).byId.get('thigh')!;
    // Knee now at (0.5, 1, 0): the thigh runs along x, centred half-way.
    expectVecClose(mat4TransformPoint(at1.world, [0, 0, 0]), [0.25, 1, 0], 1e-12);
    const axis = mat4TransformVector(at1.world, [0, 1, 0]);
    expect(Math.abs(axis[0])).toBeCloseTo(1, 12);
  });

  it('carries the thigh cylinder onto a pose given between the drawings (playback\'s inbetween), not the drawing\'s', () => {
    const c = Math.SQRT1_2 * 0.5;
    const knee: [number, number, number] = [c, 1 - c, 0];
    const pose: [number, number, number][] = [[0, 1, 0], knee, [knee[0], knee[1] - 0.5, 0]];
    const at = sampler.sample(0.5, pose);
    expect(at.drawing).toBe(0);
    expect(at.pose).toBe(pose);
    const thigh = at.byId.get('thigh')!;
    expectVecClose(mat4TransformPoint(thigh.world, [0, 0, 0]), [c / 2, 1 - c / 2, 0], 1e-12);
    const axis = mat4TransformVector(thigh.world, [0, 1, 0]);
    expectVecClose(axis.map((x) => x / length(axis)) as [number, number, number], [Math.SQRT1_2, -Math.SQRT1_2, 0].map((x) => x * Math.sign(axis[0])) as [number, number, number], 1e-12);
    // Given the drawing's own pose, the same as without one.
    const own = sampler.sample(1).byId.get('thigh')!.world;
    sampler.sample(1, sampler.drawingPoses[1]).byId.get('thigh')!.world.forEach((x, i) => expect(x).toBeCloseTo(own[i], 12));
  });

  it('moves a child with its parent and its own keys: the eye rides the thigh, twisted 90° by the thigh\'s twist key', () => {
    expectVecClose(mat4TransformPoint(sampler.sample(0).byId.get('eye')!.world, [0, 0, 0]), [0.1, 0.75, 0], 1e-12);
    // Twist 90° about the limb (rest axis +y from the knee anchor) turns the eye's +x offset to −z;
    // the swing from +y onto −x (a quarter turn about +z) leaves z alone.
    expectVecClose(mat4TransformPoint(sampler.sample(1).byId.get('eye')!.world, [0, 0, 0]), [0.25, 1, -0.1], 1e-12);
  });

  it('blinks: the eye\'s height scale eases smooth from 1 to 0.1, and it hides from time 1.5', () => {
    // easeTiming(0.5, out 0.5, in 1) = 3·0.25·0.5·(1/6) + 3·0.5·0.25 + 0.125 = 0.5625; two smooth keys blend straight.
    const eye = sampler.sample(1).byId.get('eye')!;
    expect(length(mat4TransformVector(eye.world, [0, 1, 0]))).toBeCloseTo(1 - 0.9 * 0.5625, 12);
    expect(eye.visible).toBe(true);
    expect(sampler.sample(1.5).byId.get('eye')!.visible).toBe(false);
  });

  it('renders through the moving camera object, looking down its −Z', () => {
    const cam = renderCameraAt(doc, sampler.sample(0.5));
    expect(cam).toMatchObject({ projection: 'perspective', fovY: 40, width: 640, height: 480 });
    expectVecClose(cam.position, [0.5, 1, 5], 1e-12);
    expectVecClose(cam.target, [0.5, 1, 4], 1e-12);
    expectVecClose(cam.up, [0, 1, 0], 1e-12);
    expect(renderCameraAt({ ...doc, scene: { ...doc.scene, renderCamera: null } }, sampler.sample(0.5))).toEqual(doc.scene.camera);
  });

  it('hides a child whose parent is hidden', () => {
    const hidden = { ...doc, scene: { ...doc.scene, objects: doc.scene.objects.map((o) => (o.id === 'thigh' ? { ...o, visible: false } : o)) } };
    const s = sceneSampler(hidden).sample(0);
    expect(s.byId.get('thigh')!.visible).toBe(false);
    expect(s.byId.get('eye')!.visible).toBe(false);
  });

  it('orders parents before children whatever order the file lists them in', () => {
    const reversed = [...doc.scene.objects].reverse();
    const order = objectsInParentOrder(reversed).map((o) => o.id);
    expect(order.indexOf('thigh')).toBeLessThan(order.indexOf('eye'));
  });

  it('converts colours both ways', () => {
    expect(hexToRgb('#ff8000')).toEqual([1, 128 / 255, 0]);
    expect(rgbToHex([1, 128 / 255, 0])).toBe('#ff8000');
    expect(rgbToHex([2, -1, 0.5])).toBe('#ff0080');
  });
});

import { describe, expect, it } from 'vitest';
import { expectVecClose } from '../../test-support/closeTo.ts';
import { makeKey } from '../animation/sampleTrack.ts';
import { sceneSampler } from '../animation/sceneSampler.ts';
import { eulerXYZFromQuat, mat4Compose, mat4TransformPoint, mat4TransformVector, quatFromEulerXYZ } from '../math/mat4.ts';
import { newDocument } from './newDocument.ts';
import { addObject, makeObject, removeKey, removeObject, setKey, snapToPoint, snapToSegment, updateObject, type ObjectEditResult } from './objectEdits.ts';
import type { ProjectDocument } from './schema.ts';

function must(r: ObjectEditResult): ProjectDocument {
  if (!r.ok) throw new Error(r.message);
  return r.document;
}

function arm(): ProjectDocument {
  const doc = newDocument('f0');
  doc.scene.skeleton = {
    points: [
      { id: 'sh', name: 'shoulder', rest: [0, 1.5, 0], lock: null },
      { id: 'el', name: 'elbow', rest: [0.3, 1.5, 0], lock: null },
      { id: 'wr', name: 'wrist', rest: [0.3, 1.2, 0.4], lock: null },
    ],
    segments: [
      { id: 'upper', a: 'sh', b: 'el' },
      { id: 'fore', a: 'el', b: 'wr' },
    ],
  };
  return doc;
}

describe('object edits', () => {
  it('snap a cylinder onto a segment so it spans it exactly, radius as asked', () => {
    let doc = must(addObject(arm(), makeObject('c', 'Forearm', { kind: 'cylinder', radius: 0.1, length: 1 })));
    doc = must(snapToSegment(doc, 'c', 'fore', 0.04));
    const c = doc.scene.objects[0];
    expect(c.shape).toEqual({ kind: 'cylinder', radius: 0.04, length: 0.5 });
    expect(c.parent).toEqual({ kind: 'segment', id: 'fore' });
    const world = sceneSampler(doc).sample(0).byId.get('c')!.world;
    // The cylinder's ends (local y = ±length/2) land on the elbow and the wrist.
    expectVecClose(mat4TransformPoint(world, [0, -0.25, 0]), [0.3, 1.5, 0], 1e-6);
    expectVecClose(mat4TransformPoint(world, [0, 0.25, 0]), [0.3, 1.2, 0.4], 1e-6);
  });

  it('snap a sphere onto the wrist and hook it to the forearm, so posing the forearm carries it', () => {
    let doc = must(addObject(arm(), makeObject('hand', 'Hand', { kind: 'sphere', radius: 0.05 })));
    doc = must(snapToPoint(doc, 'hand', 'wr'));
    expect(doc.scene.objects[0].parent).toEqual({ kind: 'segment', id: 'fore' });
    doc.scene.poses.f0 = { targets: {}, pins: {}, flips: {}, key: true, easeIn: 0, easeOut: 0, hold: false, positions: { sh: [0, 1.5, 0], el: [0.3, 1.5, 0], wr: [0.3, 1.5 + 0.5, 0] } };
    expectVecClose(mat4TransformPoint(sceneSampler(doc).sample(0).byId.get('hand')!.world, [0, 0, 0]), [0.3, 2, 0], 1e-9);
  });

  it('set keys in time order, replace a key at the same time, and remove one', () => {
    let doc = must(addObject(arm(), makeObject('e', 'Eye', { kind: 'sphere', radius: 0.02 })));
    doc = must(setKey(doc, 'e', 'visible', makeKey(4, [0], { interpolation: 'step' })));
    doc = must(setKey(doc, 'e', 'visible', makeKey(0, [1], { interpolation: 'step' })));
    doc = must(setKey(doc, 'e', 'visible', makeKey(4, [1], { interpolation: 'step' })));
    expect(doc.scene.objects[0].tracks.visible.map((k) => [k.time, k.value[0]])).toEqual([[0, 1], [4, 1]]);
    doc = must(removeKey(doc, 'e', 'visible', 4));
    expect(doc.scene.objects[0].tracks.visible.length).toBe(1);
    const bad = setKey(doc, 'e', 'position', makeKey(1, [1]));
    expect(bad).toEqual({ ok: false, message: 'A position key holds 3 numbers.' });
  });

  it('refuse a parent loop and an unknown object', () => {
    let doc = must(addObject(arm(), makeObject('a', 'A', { kind: 'group' })));
    doc = must(addObject(doc, { ...makeObject('b', 'B', { kind: 'group' }), parent: { kind: 'object', id: 'a' } }));
    const loop = updateObject(doc, 'a', { parent: { kind: 'object', id: 'b' } });
    expect(loop.ok).toBe(false);
    if (!loop.ok) expect(loop.message).toMatch(/^That change was refused: objects\.\d\.parent\.id: parents form a loop/);
    expect(updateObject(doc, 'zz', { name: 'x' })).toEqual({ ok: false, message: 'There is no object "zz".' });
  });

  it('delete an object: its children hang from its parent, and a deleted render camera falls back to the drawing camera', () => {
    let doc = must(addObject(arm(), makeObject('cam', 'Cam', { kind: 'camera', projection: 'perspective', fovY: 40, viewHeight: 2, near: 0.1, far: 100 })));
    doc = must(addObject(doc, { ...makeObject('g', 'G', { kind: 'group' }), parent: { kind: 'segment', id: 'upper' } }));
    doc = must(addObject(doc, { ...makeObject('k', 'K', { kind: 'box', size: [1, 1, 1] }), parent: { kind: 'object', id: 'g' } }));
    doc = { ...doc, scene: { ...doc.scene, renderCamera: 'cam' } };
    doc = must(removeObject(doc, 'g'));
    expect(doc.scene.objects.find((o) => o.id === 'k')!.parent).toEqual({ kind: 'segment', id: 'upper' });
    doc = must(removeObject(doc, 'cam'));
    expect(doc.scene.renderCamera).toBeNull();
  });
});

describe('eulerXYZFromQuat', () => {
  it('rebuilds the rotation it came from, also at gimbal lock', () => {
    for (const e of [[10, 20, 30], [-170, 80, 45], [0, 90, 0], [30, -90, 0], [179, 1, -179]] as [number, number, number][]) {
      const q = quatFromEulerXYZ(e);
      const back = quatFromEulerXYZ(eulerXYZFromQuat(q));
      for (const v of [[1, 0, 0], [0, 1, 0], [0, 0, 1]] as [number, number, number][]) {
        expectVecClose(mat4TransformVector(mat4Compose([0, 0, 0], back, [1, 1, 1]), v), mat4TransformVector(mat4Compose([0, 0, 0], q, [1, 1, 1]), v), 1e-9);
      }
    }
  });
});

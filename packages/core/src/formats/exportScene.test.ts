import { describe, expect, it } from 'vitest';
import { emptyFrame, newDocument } from '../document/newDocument.ts';
import type { ProjectDocument } from '../document/schema.ts';
import { parseBvh } from './bvh/parseBvh.ts';
import { expectGltfValid } from '../../test-support/exportReaders.ts';
import { makeObject } from '../document/objectEdits.ts';
import { exportScene } from './exportScene.ts';

/** A triangle of points (a closed loop) posed in two drawings, the second held for 3 frames. */
function triangle(): ProjectDocument {
  const doc = newDocument('d0', 'Loop');
  doc.frames = [emptyFrame('d0'), { ...emptyFrame('d1'), hold: 3 }];
  doc.scene.skeleton = {
    points: [
      { id: 'a', name: 'a', rest: [0, 0, 0], lock: null },
      { id: 'b', name: 'b', rest: [1, 0, 0], lock: null },
      { id: 'c', name: 'c', rest: [0, 1, 0], lock: null },
    ],
    segments: [
      { id: 's0', a: 'a', b: 'b' },
      { id: 's1', a: 'b', b: 'c' },
      { id: 's2', a: 'c', b: 'a' },
    ],
  };
  for (const [id, dx] of [['d0', 0], ['d1', 0.5]] as const) {
    doc.scene.poses[id] = { ...doc.scene.poses[id], targets: {}, pins: {}, flips: {}, key: true, positions: { a: [dx, 0, 0], b: [dx + 1, 0, 0], c: [dx, 1, 0] } } as ProjectDocument['scene']['poses'][string];
  }
  return doc;
}

describe('exportScene', () => {
  it('refuses an unknown format, a bad unit scale or up axis and a scene with nothing to export', () => {
    expect(exportScene(triangle(), { format: 'fbx' as never })).toEqual({ ok: false, error: 'format: expected glb, gltf, bvh, got "fbx"' });
    expect(exportScene(triangle(), { unitScale: -1 })).toEqual({ ok: false, error: 'unitScale: expected a positive number, got -1' });
    expect(exportScene(triangle(), { format: 'bvh', upAxis: 'X' as 'Y' })).toEqual({ ok: false, error: 'upAxis: expected Y or Z, got "X"' });
    expect(exportScene(newDocument('x'))).toEqual({ ok: false, error: 'the scene has no skeleton to export (build or import one first)' });
  });

  it('writes a BVH of every screen frame at the scene rate, breaking the loop at one segment and saying which', () => {
    const r = exportScene(triangle(), { format: 'bvh' });
    if (!r.ok) throw new Error(r.error);
    expect(r.value.extension).toBe('bvh');
    expect(r.value.brokenSegments).toHaveLength(1);
    const back = parseBvh(r.value.data as string);
    if (!back.ok) throw new Error(back.error);
    expect(back.clip.frameCount).toBe(4);
    expect(back.clip.frameTime).toBeCloseTo(1 / 24, 6);
    expect(r.value.jointNames).toEqual(['a', 'b', 'c']);
  });

  it('keeps a BVH in small units as precise as one in metres: the decimals grow as the unit shrinks', () => {
    // One point 1.0001234567 m from the other, a stretch, so its position is written as channels.
    const doc = newDocument('d0', 'Stick');
    doc.scene.skeleton = {
      points: [
        { id: 'a', name: 'a', rest: [0, 0, 0], lock: null },
        { id: 'b', name: 'b', rest: [1, 0, 0], lock: null },
      ],
      segments: [{ id: 's0', a: 'a', b: 'b' }],
    };
    doc.scene.poses.d0 = { ...doc.scene.poses.d0, targets: {}, pins: {}, flips: {}, key: true, positions: { a: [0, 0, 0], b: [1.0001234567, 0, 0] } } as ProjectDocument['scene']['poses'][string];
    for (const unitScale of [1, 0.001, 1e-6]) {
      const r = exportScene(doc, { format: 'bvh', unitScale });
      if (!r.ok) throw new Error(r.error);
      const values = (r.value.data as string).trim().split('\n').at(-1)!.split(' ').map(Number);
      // The root's six channels, then b's: its x position first. Six decimals of a millimetre-sized unit would keep 1.000 m.
      expect(values[6] / unitScale).toBeCloseTo(1.0001234567, 6);
    }
  });

  it('writes a valid GLB and glTF named after the project, with the given frame rate', async () => {
    const glb = exportScene(triangle(), { format: 'glb', fps: 12 });
    const gltf = exportScene(triangle(), { format: 'gltf' });
    if (!glb.ok || !gltf.ok) throw new Error('refused');
    expect([glb.value.mimeType, gltf.value.mimeType]).toEqual(['model/gltf-binary', 'model/gltf+json']);
    expect(glb.value.motion.frames).toHaveLength(2);
    await expectGltfValid(glb.value.data);
    await expectGltfValid(gltf.value.data);
    expect(JSON.parse(gltf.value.data as string).animations[0].name).toBe('Loop');
  });

  it('says what a file leaves out of the scene: BVH every object, glTF only what it cannot hold', () => {
    const doc = triangle();
    doc.scene.objects = [makeObject('ball', 'Ball', { kind: 'sphere', radius: 0.1 }), makeObject('fill', 'Fill', { kind: 'light', light: 'ambient', intensity: 0.5, castShadow: false })];
    const bvh = exportScene(doc, { format: 'bvh' });
    const glb = exportScene(doc, { format: 'glb' });
    if (!bvh.ok || !glb.ok) throw new Error('refused');
    expect(bvh.value.notes).toEqual(['BVH holds the skeleton\'s motion only; the 2 scene objects were left out (glTF carries them)']);
    expect(glb.value.notes).toEqual(['"Fill" is an ambient light, which glTF cannot hold (KHR_lights_punctual has directional, point and spot lights only); it was left out']);
    const plain = exportScene(triangle(), { format: 'bvh' });
    expect(plain.ok && plain.value.notes).toEqual([]);
  });
});

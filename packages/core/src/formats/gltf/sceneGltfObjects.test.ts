/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { AnimationMixer, LoopOnce, Vector3, type Object3D } from 'three';
import { describe, expect, it } from 'vitest';
import { expectGltfValid, loadGltfThree } from '../../../test-support/exportReaders.ts';
import { sceneSampler } from '../../animation/sceneSampler.ts';
import { parseDocument } from '../../document/loadDocument.ts';
import { mat4TransformPoint } from '../../math/mat4.ts';
import { exportScene } from '../exportScene.ts';
import { sceneGltfObjects, srgbToLinear } from './sceneGltfObjects.ts';

function fixture() {
  const r = parseDocument(readFileSync(new URL('../../document/fixtures/v4.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return r.document;
}

describe('glTF export of the costume and detail animation', () => {
  const doc = fixture();

  it('writes a GLB the Khronos validator passes, with the objects as nodes, a camera and a punctual light', async () => {
    const r = exportScene(doc, { format: 'glb' });
    if (!r.ok) throw new Error(r.error);
    await expectGltfValid(r.value.data as Uint8Array);
    const gltf = await loadGltfThree(r.value.data as Uint8Array);
    const names: string[] = [];
    gltf.scene.traverse((o) => names.push(o.name));
    for (const name of ['Thigh', 'Eye', 'Shot_camera', 'Sun', 'Rock']) expect(names).toContain(name);
    expect(names).not.toContain('Title');
    expect(gltf.cameras.length).toBe(1);
    const json = gltf.parser.json as { extensionsUsed?: string[]; extensions?: { KHR_lights_punctual: { lights: { type: string; intensity: number }[] } } };
    expect(json.extensionsUsed).toEqual(['KHR_lights_punctual']);
    expect(json.extensions!.KHR_lights_punctual.lights).toMatchObject([{ type: 'directional', intensity: 2.5 }]);
  });

  it('moves every object as the editor shows it, on every frame, read back by three.js', async () => {
    const r = exportScene(doc, { format: 'glb' });
    if (!r.ok) throw new Error(r.error);
    const gltf = await loadGltfThree(r.value.data as Uint8Array);
    const byName = new Map<string, Object3D>();
    gltf.scene.traverse((o) => byName.set(o.name, o));
    const mixer = new AnimationMixer(gltf.scene);
    const action = mixer.clipAction(gltf.animations[0]);
    action.setLoop(LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const sampler = sceneSampler(doc);
    const v = new Vector3();
    const fps = r.value.motion.fps;
    let worst = 0;
    // At the file's own key times (float32): a STEP track switches exactly there.
    const times = gltf.animations[0].tracks[0].times;
    expect(times.length).toBe(r.value.motion.frames.length);
    for (let k = 0; k < times.length; k++) {
      mixer.setTime(times[k]);
      gltf.scene.updateMatrixWorld(true);
      const s = sampler.sample((k * doc.scene.fps) / fps);
      for (const [id, name] of [['thigh', 'Thigh'], ['eye', 'Eye'], ['shotcam', 'Shot_camera'], ['rock', 'Rock']] as const) {
        // A point off the object's origin checks its rotation and scale too.
        const want = mat4TransformPoint(s.byId.get(id)!.world, [0.1, 0.2, 0.3]);
        byName.get(name)!.localToWorld(v.set(0.1, 0.2, 0.3));
        if (!s.byId.get(id)!.visible) continue;
        worst = Math.max(worst, Math.hypot(v.x - want[0], v.y - want[1], v.z - want[2]));
      }
    }
    expect(worst).toBeLessThan(1e-5);
  });

  it('writes a hidden frame as scale 0, hangs segment riders under the segment\'s joint, and leaves out, with a note, what glTF cannot hold', () => {
    const r = exportScene(doc, { format: 'glb' });
    if (!r.ok) throw new Error(r.error);
    const baked = sceneGltfObjects(doc, r.value.motion);
    const eye = baked.objects.find((o) => o.name === 'Eye')!;
    expect(eye.visible).toEqual([true, true, false]);
    expect(eye.joint).toBe(0); // s1's tip from the knee-rooted tree is the hip
    expect(baked.objects.find((o) => o.name === 'Sun')!.joint).toBeNull();
    expect(baked.notes).toEqual(['"Title" (text) is an overlay on the shot\'s screen, which glTF has no place for; it was left out']);
  });

  it('converts sRGB to linear light with the exact curve', () => {
    expect(srgbToLinear(0)).toBe(0);
    expect(srgbToLinear(1)).toBeCloseTo(1, 15);
    expect(srgbToLinear(0.5)).toBeCloseTo(0.21404114, 8);
  });
});

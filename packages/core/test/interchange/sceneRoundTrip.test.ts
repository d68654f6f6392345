import { describe, expect, it } from 'vitest';
import { expectGltfValid, gltfJointPositions, loadGltfThree, readBvhOurs, readBvhThree, worstError, worstNamedError } from '../../test-support/exportReaders.ts';
import { listMocapClips, readMocapClip } from '../../test-support/mocapClips.ts';
import { parseDocument } from '../../src/document/loadDocument.ts';
import { serializeDocument } from '../../src/document/serializeDocument.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from '../../src/formats/bvh/bvhToSkeleton.ts';
import { bvhToScene } from '../../src/formats/bvh/bvhToScene.ts';
import { parseBvh } from '../../src/formats/bvh/parseBvh.ts';
import { figureHeight } from '../../src/formats/checkMotion.ts';
import { exportScene } from '../../src/formats/exportScene.ts';
import type { WorldPoint } from '../../src/math/vec3.ts';

/** Drawings kept per clip: enough to cover the motion, few enough to keep the suite quick. */
const DRAWINGS_PER_CLIP = 24;

/**
 * Every shared clip as a user takes it: BVH → a Flipbook3D scene (bvhToScene, saved and
 * reloaded as a .flipbook3d file) → exported BVH, GLB and glTF → read back by our BVH reader,
 * three.js's BVHLoader and GLTFLoader, and the Khronos validator. Every joint must land where
 * the capture put it, to 1e-4 of the figure's height, on every exported frame.
 */
describe.each(listMocapClips().map((c) => [c.file, c] as const))('%s', (_file, info) => {
  const text = readMocapClip(info);
  const parsed = parseBvh(text);
  if (!parsed.ok) throw new Error(parsed.error);
  const clip = parsed.clip;
  const step = Math.max(1, Math.floor(clip.frameCount / DRAWINGS_PER_CLIP));

  it.each([
    ['every joint, own names, through BVH and GLB', 'full', 'skeleton'],
    ['the biped, Mixamo names, through BVH and glTF', 'major-limbs', 'mixamo'],
  ] as const)('round-trips %s', async (_label, skeletonKind, naming) => {
    // The true capture rate, not the header's (wrong for some families); fps 24 keeps every clip's scene in range.
    const made = bvhToScene(text, { skeleton: skeletonKind, names: skeletonKind === 'full' ? 'bvh' : 'biped', captureFps: info.trueFps, step, fps: 24 });
    if (!made.ok) throw new Error(made.error);
    const loaded = parseDocument(serializeDocument(made.value.document));
    if (!loaded.ok) throw new Error(loaded.error.message);
    const doc = loaded.document;

    // The capture itself, independently of the scene: positions of the same skeleton at the drawings' frames.
    const reference = bvhToSkeleton(clip, { majorLimbs: skeletonKind === 'major-limbs', names: skeletonKind === 'full' ? 'bvh' : 'biped' });
    if (!reference.ok) throw new Error(reference.error);
    const expected: WorldPoint[][] = made.value.captureFrames.map((f) => bvhSkeletonPositions(clip, reference.mapping, f));
    expect(doc.scene.skeleton.points.map((p) => p.name)).toEqual(reference.skeleton.joints.map((j) => j.name));
    const tol = 1e-4 * figureHeight(reference.skeleton);

    const bvh = exportScene(doc, { format: 'bvh', naming });
    if (!bvh.ok) throw new Error(bvh.error);
    expect(bvh.value.motion.frames).toHaveLength(expected.length);
    const bvhText = bvh.value.data as string;
    const names = bvh.value.jointNames;
    expect(worstNamedError(names, expected, readBvhOurs(bvhText))).toBeLessThan(tol);
    expect(worstNamedError(names, expected, readBvhThree(bvhText))).toBeLessThan(tol);

    const gltf = exportScene(doc, { format: skeletonKind === 'full' ? 'glb' : 'gltf', naming });
    if (!gltf.ok) throw new Error(gltf.error);
    await expectGltfValid(gltf.value.data);
    const got = gltfJointPositions(await loadGltfThree(gltf.value.data), doc.scene.skeleton.points.length);
    expect(worstError(got, expected)).toBeLessThan(tol);
  });
});


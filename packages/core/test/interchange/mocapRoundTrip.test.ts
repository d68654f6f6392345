import { describe, expect, it } from 'vitest';
import { expectGltfValid, gltfJointPositions, loadGltfThree, readBvhOurs, readBvhThree, worstError, worstNamedError } from '../../test-support/exportReaders.ts';
import { listMocapClips, readMocapClip } from '../../test-support/mocapClips.ts';
import { bvhSkeletonPositions, bvhToSkeleton } from '../../src/formats/bvh/bvhToSkeleton.ts';
import { parseBvh } from '../../src/formats/bvh/parseBvh.ts';
import { writeBvh } from '../../src/formats/bvh/writeBvh.ts';
import { figureHeight } from '../../src/formats/checkMotion.ts';
import { writeGlb } from '../../src/formats/gltf/writeGltf.ts';
import type { WorldPoint } from '../../src/math/vec3.ts';

/** Frames kept per clip: enough to cover the motion, few enough to keep the suite quick. */
const FRAMES_PER_CLIP = 24;

/**
 * Every shared clip, as the app would take it: BVH → Flipbook3D skeleton + positions (all
 * points, and the 19-point biped with Mixamo names) → BVH and GLB → read back by our reader,
 * three.js's BVHLoader and GLTFLoader, and the Khronos validator.
 */
describe.each(listMocapClips().map((c) => [c.file, c] as const))('%s', (_file, info) => {
  const parsed = parseBvh(readMocapClip(info));
  if (!parsed.ok) throw new Error(parsed.error);
  const clip = parsed.clip;
  const step = Math.max(1, Math.floor(clip.frameCount / FRAMES_PER_CLIP));

  it.each([
    ['every point', false],
    ['the major-limbs biped, Mixamo names', true],
  ] as const)('round-trips %s through BVH and GLB', async (_label, majorLimbs) => {
    const made = bvhToSkeleton(clip, { majorLimbs });
    if (!made.ok) throw new Error(made.error);
    const { skeleton, mapping } = made;
    const frames: WorldPoint[][] = [];
    for (let f = 0; f < clip.frameCount; f += step) frames.push(bvhSkeletonPositions(clip, mapping, f));
    const motion = { frames, fps: info.trueFps / step };
    const naming = majorLimbs ? 'mixamo' : 'skeleton';
    const tol = 1e-4 * figureHeight(skeleton);

    const bvh = writeBvh(skeleton, motion, { naming });
    expect(worstNamedError(bvh.jointNames, frames, readBvhOurs(bvh.text))).toBeLessThan(tol);
    expect(worstNamedError(bvh.jointNames, frames, readBvhThree(bvh.text))).toBeLessThan(tol);

    const glb = writeGlb(skeleton, motion, { naming });
    await expectGltfValid(glb.bytes);
    const got = gltfJointPositions(await loadGltfThree(glb.bytes), skeleton.joints.length);
    expect(worstError(got, frames)).toBeLessThan(1e-6 * figureHeight(skeleton));
  });
});

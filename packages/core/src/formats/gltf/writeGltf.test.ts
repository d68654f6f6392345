import { describe, expect, it } from 'vitest';
import { expectGltfValid as expectValid, gltfJointPositions as threeJointPositions, loadGltfThree as loadWithThree, worstError } from '../../../test-support/exportReaders.ts';
import { listMocapClips, readMocapClip } from '../../../test-support/mocapClips.ts';
import { closedQuad } from '../../../test-support/skeletonFixtures.ts';
import type { WorldPoint } from '../../math/vec3.ts';
import { makeSkeleton, type Skeleton } from '../../skeleton/skeleton.ts';
import { bvhClipPositions, bvhPositionAt } from '../bvh/bvhForwardKinematics.ts';
import { parseBvh } from '../bvh/parseBvh.ts';
import { figureHeight } from '../checkMotion.ts';
import { writeGlb, writeGltf } from './writeGltf.ts';

/** A real clip as points (every joint and End Site), subsampled. */
function clipMotion(file: string, step: number): { skeleton: Skeleton; frames: WorldPoint[][]; fps: number } {
  const info = listMocapClips().find((c) => c.file === file)!;
  const r = parseBvh(readMocapClip(info));
  if (!r.ok) throw new Error(r.error);
  const clip = r.clip;
  const pos = bvhClipPositions(clip);
  const skeleton = makeSkeleton({
    joints: clip.joints.map((j, i) => ({ name: j.name, rest: bvhPositionAt(pos, 0, i) })),
    segments: clip.joints.filter((j) => j.parent >= 0).map((j) => [clip.joints[j.parent].name, j.name]),
  });
  const frames: WorldPoint[][] = [];
  for (let f = 0; f < clip.frameCount; f += step) frames.push(clip.joints.map((_, j) => bvhPositionAt(pos, f, j)));
  return { skeleton, frames, fps: info.trueFps / step };
}

describe('writeGlb / writeGltf', () => {
  it('writes the degenerate cases validly: a lone joint, and a motion with no frames (no animation)', async () => {
    const lone = makeSkeleton({ joints: [{ name: 'a', rest: [0, 0, 0] }], segments: [] });
    const frames: WorldPoint[][] = [[[1, 2, 3]]];
    const out = writeGlb(lone, { frames, fps: 24 });
    await expectValid(out.bytes);
    expect(worstError(threeJointPositions(await loadWithThree(out.bytes), 1), frames)).toBeLessThan(1e-6);
    const still = writeGltf(closedQuad(), { frames: [], fps: 24 });
    await expectValid(still.text);
    expect(JSON.parse(still.text).animations).toBeUndefined();
  });

  it('writes a GLB the Khronos validator passes with no errors, warnings, infos or hints', async () => {
    const s = closedQuad();
    const frames = [s.joints.map((j) => j.rest), s.joints.map((j): WorldPoint => [j.rest[0] + 1, j.rest[1], j.rest[2]])];
    const out = writeGlb(s, { frames, fps: 24 });
    expect(out.brokenSegments).toEqual(['c>d']);
    await expectValid(out.bytes);
  });

  it('writes a .gltf with an embedded buffer that validates and loads to the same joints', async () => {
    const s = closedQuad();
    const frames = [s.joints.map((j) => j.rest), s.joints.map((j): WorldPoint => [j.rest[1], -j.rest[0], j.rest[2] + 0.5])];
    const out = writeGltf(s, { frames, fps: 10 });
    expect(out.text).toContain('"uri":"data:application/octet-stream;base64,');
    await expectValid(out.text);
    expect(worstError(threeJointPositions(await loadWithThree(out.text), 4), frames)).toBeLessThan(1e-6);
  });

  it('hangs disconnected parts under flipbook_root, still valid and exact', async () => {
    const s = makeSkeleton({
      joints: [
        { name: 'a', rest: [0, 0, 0] },
        { name: 'b', rest: [0, 1, 0] },
        { name: 'lone', rest: [2, 0, 0] },
      ],
      segments: [['a', 'b']],
    });
    const frames: WorldPoint[][] = [
      [[0, 0, 0], [0, 1, 0], [2, 0, 0]],
      [[1, 0, 0], [1, 0, 1], [3, 1, 0]],
    ];
    const out = writeGlb(s, { frames, fps: 12 }, { naming: 'mixamo' });
    await expectValid(out.bytes);
    const gltf = await loadWithThree(out.bytes);
    expect(gltf.parser.json.nodes[3].name).toBe('flipbook_root');
    expect(worstError(threeJointPositions(gltf, 3), frames)).toBeLessThan(1e-6);
  });

  it('binds extra meshes rigidly to their joint, and refuses a mesh with an out-of-range index', async () => {
    const s = closedQuad();
    const rest = s.joints.map((j) => j.rest);
    const tri = { name: 'flag', joint: 1, positions: [1, 0, 0, 1.2, 0, 0, 1, 0.2, 0], indices: [0, 1, 2], color: [1, 0, 0, 1] as [number, number, number, number] };
    const out = writeGlb(s, { frames: [rest], fps: 24 }, { meshes: [tri], stickFigure: false });
    await expectValid(out.bytes);
    expect(() => writeGlb(s, { frames: [rest], fps: 24 }, { meshes: [{ ...tri, indices: [0, 1, 3] }] })).toThrow(
      'writeGltf: meshes[0] ("flag"): indices must be triangles of vertex indices below 3',
    );
  });

  it('uses 16-bit joint indices past 256 joints and still validates and loads exactly', async () => {
    const n = 300;
    const s = makeSkeleton({
      joints: Array.from({ length: n }, (_, i) => ({ name: `j${i}`, rest: [Math.cos(i / 7) * i * 0.01, i * 0.01, Math.sin(i / 7) * i * 0.01] as WorldPoint })),
      segments: Array.from({ length: n - 1 }, (_, i) => [`j${i}`, `j${i + 1}`] as [string, string]),
    });
    const rest = s.joints.map((j) => j.rest);
    const bent = rest.map((p): WorldPoint => [p[0] + 0.3, p[1], p[2]]);
    const out = writeGlb(s, { frames: [rest, bent], fps: 24 });
    await expectValid(out.bytes);
    const gltf = await loadWithThree(out.bytes);
    expect(gltf.parser.json.accessors[gltf.parser.json.meshes[0].primitives[0].attributes.JOINTS_0].componentType).toBe(5123);
    expect(worstError(threeJointPositions(gltf, n), [rest, bent])).toBeLessThan(1e-5);
  });

  it.each([
    ['yuki-koyama__bvh11/cmu_131_01_start_walk_stop.bvh', 10],
    ['DragonForgedTheArtist__IClone-CMU-Mocap/cmu_05_02_dance_pirouette_cc.bvh', 6],
  ])('puts every joint of %s where three.js GLTFLoader finds it, to 1e-6 of the figure height', async (file, step) => {
    const { skeleton, frames, fps } = clipMotion(file, step);
    // Centimetre-ish files: export in metres, compare in metres.
    const unitScale = 0.01;
    const out = writeGlb(skeleton, { frames, fps }, { unitScale });
    await expectValid(out.bytes);
    const got = threeJointPositions(await loadWithThree(out.bytes), skeleton.joints.length);
    const want = frames.map((fr) => fr.map((p): WorldPoint => [p[0] * unitScale, p[1] * unitScale, p[2] * unitScale]));
    expect(worstError(got, want)).toBeLessThan(1e-6 * figureHeight(skeleton) * unitScale);
  });
});
